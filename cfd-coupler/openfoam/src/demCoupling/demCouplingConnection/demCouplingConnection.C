/*---------------------------------------------------------------------------*\
    demCouplingConnection: the link to the DEM side (see demCouplingConnection.H).
\*---------------------------------------------------------------------------*/

#include "demCouplingConnection.H"
#include "demCouplingTools.H"
#include "fvCFD.H"
#include "IFstream.H"
#include "IStringStream.H"

#include "jkrflow/coupler/intercomm.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>

const Foam::scalar Foam::demCouplingConnection::handshakeTimeoutDefault = 300;
const Foam::scalar Foam::demCouplingConnection::exchangeTimeoutDefault = 300;
const Foam::scalar Foam::demCouplingConnection::disconnectTimeoutDefault = 60;


Foam::demCouplingConnection::demCouplingConnection(int& argc, char**& argv)
:
    coupled_(false),
    ownMpi_(false),
    inter_(MPI_COMM_NULL),
    handshakeTimeout_(handshakeTimeoutDefault),
    exchangeTimeout_(exchangeTimeoutDefault)
{
    // Coupled, MPI must be up to reach the parent: with -parallel OpenFOAM starts it, without
    // (one CFD rank) this solver does.
    bool parallel = false;
    for (int i = 1; i < argc; i++)
    {
        coupled_ = coupled_ || std::strcmp(argv[i], "-coupled") == 0;
        parallel = parallel || std::strcmp(argv[i], "-parallel") == 0;
    }
    if (coupled_ && !parallel)
    {
        MPI_Init(&argc, &argv);
        ownMpi_ = true;
    }
}


void Foam::demCouplingConnection::connect(const argList& args)
{
    if (!coupled_) return;

    // The timeouts of the handshake and the session, needed before the case is read: from the
    // case's coupling dictionary if it reads, else the defaults. demCoupling reads it again, checks
    // the values against these and names any error once the DEM side watches this process.
    handshakeTimeout_ = handshakeTimeoutDefault;
    exchangeTimeout_ = exchangeTimeoutDefault;
    {
        const fileName path(args.rootPath()/args.globalCaseName()/"constant"/"demCouplingProperties");
        const bool throwing = FatalError.throwExceptions(true);
        const bool throwingIO = FatalIOError.throwExceptions(true);
        try
        {
            IFstream is(path);
            if (is.good())
            {
                const dictionary props(is);
                handshakeTimeout_ = props.lookupOrDefault<scalar>("handshakeTimeout", handshakeTimeout_);
                exchangeTimeout_ = props.lookupOrDefault<scalar>("exchangeTimeout", exchangeTimeout_);
            }
        }
        catch (const Foam::error& e)
        {
            timeoutsError_ = e.message();
            handshakeTimeout_ = handshakeTimeoutDefault;
            exchangeTimeout_ = exchangeTimeoutDefault;
        }
        FatalError.throwExceptions(throwing);
        FatalIOError.throwExceptions(throwingIO);
        // A value the wait cannot use: the defaults for the handshake, the error from demCoupling
        if (!(handshakeTimeout_ > 0) || !std::isfinite(handshakeTimeout_)) handshakeTimeout_ = handshakeTimeoutDefault;
        if (!(exchangeTimeout_ > 0) || !std::isfinite(exchangeTimeout_)) exchangeTimeout_ = exchangeTimeoutDefault;
    }

    try
    {
        inter_ = jkrflow::coupler::parent_intercomm();
        jkrflow::coupler::handshake(inter_, MPI_COMM_WORLD, jkrflow::coupler::Role::cfd, handshakeTimeout_);
        session_.reset(new jkrflow::coupler::CfdSession(inter_, MPI_COMM_WORLD, exchangeTimeout_));
        setup_ = session_->receive_setup();
    }
    catch (const std::exception& e)
    {
        FatalErrorInFunction << e.what() << exit(FatalError);
    }
}


// The Time of the run: the case's own (controlDict startFrom, typically latestTime), except when
// LAMMPS continues a coupled run from a restart file. Then the run starts from the time folder
// this solver wrote with that restart file: the one whose uniform/jkrflowCoupling records the
// restart's DEM step (latestTime may be later: the run went on after the restart was written),
// and the Time is built from the case's controlDict with startFrom startTime there and
// deltaT = N dt_DEM, so that backward's first "previous step" is the coupled step. The master
// picks the folder for every rank; a missing one (removed, or purged: purgeWrite) is the reason
// the setup is refused (startError, the first of any rank's).
Foam::autoPtr<Foam::Time> Foam::demCouplingConnection::createTime(const argList& args)
{
    autoPtr<Foam::Time> runTimePtr;
    if (coupled_ && setup_.restarted)
    {
        const jkrflow::coupler::Setup& setup = setup_;
        word found;
        if (Pstream::master())
        {
            // The DEM step a folder's uniform/jkrflowCoupling records (-1: none, or unreadable: a
            // file cut short by a killed job must not make the restart impossible)
            auto recordedStep = [](const fileName& state) -> long long
            {
                std::ifstream in(state.c_str());
                std::stringstream text;
                text << in.rdbuf();
                std::smatch m;
                const std::string t = text.str();
                return std::regex_search(t, m, std::regex("demStep\\s+\"([0-9]+)\"")) ? std::stoll(m[1]) : -1;
            };
            const instantList times = Foam::Time::findTimes(args.path());
            const scalar near = 0.5*setup.steps_per_exchange*setup.dt_dem;
            scalar best = GREAT;
            // Folders near the recorded time first; all of them only if none of those has the step.
            for (const bool all : {false, true})
            {
                forAll(times, i)
                {
                    const scalar off = mag(times[i].value() - setup.cfd_time);
                    if (!all && off > near) continue;
                    if (recordedStep(args.path()/times[i].name()/"uniform"/"jkrflowCoupling") != setup.step) continue;
                    if (off < best)
                    {
                        best = off;
                        found = times[i].name();
                    }
                }
                if (!found.empty()) break;
            }
            if (!found.empty() && best > near)
            {
                startError_ = "the time folder " + found + " holds the fields of DEM step " + std::to_string(setup.step)
                    + " but the LAMMPS restart file names CFD time " + demCouplingTools::number(setup.cfd_time);
            }
        }
        Pstream::scatter(found);
        if (found.empty())
        {
            startError_ = "the fields written with the LAMMPS restart file (DEM step " + std::to_string(setup.step)
                + ", CFD time " + demCouplingTools::number(setup.cfd_time) + ") are not in the case " + args.path()
                + " (removed, or purged: purgeWrite in system/controlDict)";
        }
        else
        {
            Info<< "jkrflow coupling: LAMMPS continues from its restart file at DEM step " << label(setup.step)
                << ": starting from time " << found << " (not the case's startFrom)" << nl << endl;
            dictionary control(IFstream(args.rootPath()/args.globalCaseName()/"system"/Foam::Time::controlDictName)());
            control.set("startFrom", word("startTime"));
            control.set("startTime", readScalar(IStringStream(found)()));
            control.set("deltaT", setup.steps_per_exchange*setup.dt_dem);
            Info<< "Create time\n" << endl;
            runTimePtr.reset(new Foam::Time(control, args.rootPath(), args.caseName()));
            // The folder's own name (OpenFOAM formats the start time before it reads timePrecision and
            // may miss a folder whose name has fewer digits than the value), and the exact time the
            // solver had when it wrote it (the name may have fewer digits than that).
            runTimePtr->setTime(instant(setup.cfd_time, found), runTimePtr->timeIndex());
        }
    }
    if (!runTimePtr.valid())
    {
        Info<< "Create time\n" << endl;
        runTimePtr.reset(new Foam::Time(Foam::Time::controlDictName, args));
    }
    return runTimePtr;
}


void Foam::demCouplingConnection::close(const scalar timeout)
{
    session_.reset();
    jkrflow::coupler::disconnect(inter_, timeout);
    if (ownMpi_) MPI_Finalize();
    ownMpi_ = false;
}
