/*---------------------------------------------------------------------------*\
    demCoupling: the CFD side of the jkrflow coupling (see demCoupling.H).
\*---------------------------------------------------------------------------*/

#include "demCoupling.H"
#include "demCouplingTools.H"

#include "jkrflow/coupler/layout.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>

namespace cpl = jkrflow::coupler;

namespace Foam
{
    defineTypeNameAndDebug(demCoupling, 0);
}


Foam::demCoupling::demCoupling
(
    demCouplingConnection& connection,
    Time& runTime,
    const fvMesh& mesh,
    const dimensionedScalar& nu,
    volVectorField& U,
    const volScalarField& p,
    const label pRefCell,
    volScalarField& alpha,
    surfaceScalarField& alphaPhi,
    const surfaceScalarField& phi,
    const bool alphaHistory
)
:
    regIOobject
    (
        IOobject(typeName, runTime.timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE)
    ),
    session_(connection.session()),
    setup_(connection.setup()),
    runTime_(runTime),
    mesh_(mesh),
    U_(U),
    p_(p),
    pRefCell_(pRefCell),
    alpha_(alpha),
    alphaPhi_(alphaPhi),
    phi_(phi),
    alphaHistory_(alphaHistory),
    state_
    (
        IOobject
        (
            "jkrflowCoupling", runTime.timeName(), "uniform", runTime,
            IOobject::READ_IF_PRESENT, IOobject::AUTO_WRITE
        )
    ),
    dict_
    (
        IOobject("demCouplingProperties", runTime.constant(), mesh, IOobject::READ_IF_PRESENT, IOobject::NO_WRITE)
    ),
    handshakeTimeout_(demCouplingConnection::handshakeTimeoutDefault),
    exchangeTimeout_(demCouplingConnection::exchangeTimeoutDefault),
    disconnectTimeout_(demCouplingConnection::disconnectTimeoutDefault),
    continuityCorrection_(true),
    particles_(connection.setup()),
    step_(0),
    advance_(false),
    sentFirst_(false),
    step0_(connection.setup().step),
    steps_(0),
    lastWritten_(-1),
    CoWarned_(0),
    laggedWarned_(false),
    pressureImpulse_(Foam::vector::zero),
    exchangeValues_(10, 0.0),
    sourceStart_(Foam::vector::zero),
    tLocate_(0),
    tAlpha_(0),
    tSolve_(0),
    tSample_(0),
    waitFirst_(-1),
    tStep_(0)
{
    // The DEM step the fields of each time folder belong to tells whether the case's fields are
    // those of the particles: a LAMMPS run that continues from a restart file must find the step
    // of that file, and a fresh LAMMPS run on the fields of an earlier coupled run is told so
    // (alpha and the flow hold the effect of other particles).
    std::string error = connection.startError();
    {
        bool recorded = state_.found("demStep");
        std::int64_t written = -1;
        if (recorded)
        {
            // A file edited or cut short by hand must give the refusal's message, not an abort
            const std::string text = state_.get<Foam::string>("demStep");
            char* end = nullptr;
            errno = 0;
            const long long value = std::strtoll(text.c_str(), &end, 10);
            if (text.empty() || *end != '\0' || errno == ERANGE)
            {
                recorded = false;
                if (error.empty())
                {
                    error = "the DEM step recorded in " + runTime.timeName() + "/uniform/jkrflowCoupling, '" + text
                        + "', is not a step number";
                }
            }
            else
            {
                written = value;
            }
        }
        if (setup_.restarted && error.empty() && written != setup_.step)
        {
            error = "the fields of time " + runTime.timeName() + " were written at DEM step "
                + (recorded ? std::to_string(written) : std::string("(none recorded)"))
                + ", but LAMMPS continues from its restart file at DEM step " + std::to_string(setup_.step);
        }
        if (!setup_.restarted && recorded)
        {
            WarningInFunction
                << "the fields of time " << runTime.timeName() << " are those of a coupled run at DEM step "
                << label(written) << ", and LAMMPS starts afresh at step " << label(setup_.step)
                << ": the flow and alpha_f start from the earlier particles' (start from a single-phase time"
                << " for a new run)" << endl;
        }
        // One verdict for all CFD ranks: the first reason any of them found (the state is a global
        // object, read from the master's copy, so all see the same step; the start error may still
        // differ by rank).
        error = demCouplingTools::firstError(error);
    }

    // A misspelt entry would otherwise leave its default in force without a word.
    const wordList known
    {
        "FoamFile", "momentumCoupling", "alphaMin", "continuityCorrection", "volumeFraction", "sampling", "smoothing",
        "particleLocator", "fluidSampler", "log", "handshakeTimeout", "exchangeTimeout", "disconnectTimeout"
    };
    for (const word& key : dict_.toc())
    {
        if (!known.found(key))
        {
            std::string expected;
            for (label k = 1; k < known.size(); k++) expected += (k > 1 ? ", " : "") + known[k];
            FatalIOErrorInFunction(dict_) << "unknown entry " << key << " (expected " << expected.c_str() << ")"
                << exit(FatalIOError);
        }
    }
    momentum_ = momentumCoupling::New(mesh, dict_);
    voidFraction_ = voidFraction::New(mesh, dict_);
    continuityCorrection_ = dict_.lookupOrDefault<Switch>("continuityCorrection", true);
    locator_ = particleLocator::New(mesh, dict_);
    sampler_ = fluidSampler::New(mesh, dict_);
    // The timeouts the connection used (it read them before the case), checked here
    handshakeTimeout_ = dict_.lookupOrDefault<scalar>("handshakeTimeout", handshakeTimeout_);
    exchangeTimeout_ = dict_.lookupOrDefault<scalar>("exchangeTimeout", exchangeTimeout_);
    disconnectTimeout_ = dict_.lookupOrDefault<scalar>("disconnectTimeout", disconnectTimeout_);
    const std::pair<const char*, scalar> timeouts[3] =
    {
        {"handshakeTimeout", handshakeTimeout_}, {"exchangeTimeout", exchangeTimeout_},
        {"disconnectTimeout", disconnectTimeout_}
    };
    for (const auto& t : timeouts)
    {
        if (!(t.second > 0) || !std::isfinite(t.second))
        {
            FatalIOErrorInFunction(dict_) << t.first << ' ' << t.second << " must be > 0 (s)" << exit(FatalIOError);
        }
    }
    // The values the connection waits with must be these (it read the file before the case)
    if (connection.coupled()
     && (handshakeTimeout_ != connection.handshakeTimeout() || exchangeTimeout_ != connection.exchangeTimeout()))
    {
        FatalIOErrorInFunction(dict_)
            << "handshakeTimeout " << handshakeTimeout_ << " and exchangeTimeout " << exchangeTimeout_
            << " differ from the " << connection.handshakeTimeout() << " and " << connection.exchangeTimeout()
            << " s the connection waits with: it could not read " << dict_.objectPath()
            << " before the case" << (connection.timeoutsError().empty() ? "" : ": ")
            << connection.timeoutsError().c_str() << exit(FatalIOError);
    }
    // The log of each exchange: a function object run by this coupling, not by the controlDict
    dictionary logDict(dict_.subOrEmptyDict("log"));
    if (!logDict.found("type")) logDict.add("type", word("demCouplingLog"));
    {
        // Named here as the log entry's error, not as functionObject's list of every type: the
        // libraries it names first, as functionObject::New would
        const word logType(logDict.get<word>("type"));
        if (logDict.found("libs"))
        {
            const_cast<Time&>(runTime).libs().open(logDict, "libs", functionObject::dictionaryConstructorTablePtr_);
        }
        if (!functionObject::dictionaryConstructorTablePtr_->found(logType))
        {
            FatalIOErrorInFunction(dict_) << "log { type " << logType << "; } is not a function object"
                << " (demCouplingLog is the coupling's own; libs must load another)" << exit(FatalIOError);
        }
    }
    log_ = functionObject::New("demCouplingLog", runTime, logDict);

    OStringStream settings;
    momentum_->writeSettings(settings);
    voidFraction_->writeSettings(settings);
    settings << "; continuityCorrection " << Switch(continuityCorrection_);
    sampler_->writeSettings(settings);
    locator_->writeSettings(settings);
    settings << "; log " << log_->type() << "; handshakeTimeout " << handshakeTimeout_
        << "; exchangeTimeout " << exchangeTimeout_ << "; disconnectTimeout " << disconnectTimeout_;
    Info<< "demCouplingProperties: " << settings.str().c_str() << nl << endl;
    // (the session waits at least the DEM side's idle timeout once it has the setup)
    Info<< "jkrflow coupling: waits for the DEM side up to " << max(exchangeTimeout_, setup_.idle_timeout_s)
        << " s (exchangeTimeout " << exchangeTimeout_ << ", the DEM side's idle timeout "
        << setup_.idle_timeout_s << ")" << nl << endl;

    // The case must be the DEM side's: its viscosity, and a mesh that fills the DEM box along the
    // periodic directions (the cyclic patches are the box's periodic faces).
    const double nuDem = setup_.mu_f/setup_.rho_f;
    if (error.empty() && std::abs(nu.value() - nuDem) > 1e-6*nuDem)
    {
        error = "the kinematic viscosity nu = " + std::to_string(nu.value())
            + " of constant/transportProperties differs from mu/rho = " + std::to_string(nuDem)
            + " of fix fluid/force";
    }
    const boundBox global(mesh.points(), true);
    for (int d = 0; d < 3 && error.empty(); d++)
    {
        const double L = setup_.hi[d] - setup_.lo[d];
        if (setup_.periodic[d]
         && (std::abs(global.min()[d] - setup_.lo[d]) > 1e-9*L || std::abs(global.max()[d] - setup_.hi[d]) > 1e-9*L))
        {
            error = std::string("the mesh spans ") + std::to_string(global.min()[d]) + " .. "
                + std::to_string(global.max()[d]) + " along the periodic direction " + char('x' + d)
                + ", the LAMMPS box " + std::to_string(setup_.lo[d]) + " .. " + std::to_string(setup_.hi[d]);
        }
    }
    const boundBox local(mesh.points(), false);
    cpl::Box mine;
    for (int d = 0; d < 3; d++)
    {
        mine.lo[d] = local.min()[d];
        mine.hi[d] = local.max()[d];
    }
    try
    {
        session_.send_domain(error, setup_.rho_f, setup_.mu_f, mine);
    }
    catch (const std::exception& e)
    {
        FatalErrorInFunction << e.what() << exit(FatalError);
    }
    if (!error.empty())
    {
        FatalErrorInFunction << "jkrflow coupling refused: " << error.c_str() << exit(FatalError);
    }
    Info<< "jkrflow coupling: CFD step " << setup_.steps_per_exchange*setup_.dt_dem << " s = "
        << setup_.steps_per_exchange << " DEM steps, " << (setup_.two_way ? "two-way" : "one-way")
        << (setup_.lagged ? ", lagged (the particles get the field before each step and move on while it steps)" : "")
        << (setup_.vorticity ? "" : "; no lift or torque on the DEM side: the vorticity is not sampled")
        << nl << endl;

    // alpha's stored levels are this run's only if the DEM side continues the run they were
    // written with; otherwise (a fresh DEM start) they are set at the first exchange.
    alphaHistory_ = alphaHistory_ && twoWay() && setup_.restarted;
    if (!twoWay())
    {
        alpha_ = dimensionedScalar("one", dimless, 1.0);
        alpha_.oldTime() = alpha_;
        alpha_.oldTime().oldTime() = alpha_;
        alpha_.writeOpt() = IOobject::NO_WRITE;
        alphaPhi_ = phi_;   // (built from a two-way run's alphaf, if the start time has one)
    }

    // The fluid's clock is the DEM side's: the step is exactly N DEM steps. No adjustment to write
    // times (adjustableRunTime would change it) and no Courant control (adjustTimeStep).
    runTime_.setDeltaT(setup_.steps_per_exchange*setup_.dt_dem, false);
    runTime_.setEndTime(GREAT);
    if (runTime_.controlDict().lookupOrDefault("adjustTimeStep", false))
    {
        Info<< "jkrflow coupling: adjustTimeStep is ignored: the CFD step is every N DEM steps" << nl;
    }
}


void Foam::demCoupling::recordDemStep(const std::int64_t demStep)
{
    state_.set("demStep", Foam::string(std::to_string(demStep)));
}


bool Foam::demCoupling::loop()
{
    const scalar dtCfd = setup_.steps_per_exchange*setup_.dt_dem;
    for (;;)
    {
        std::int64_t step = 0;
        const cpl::Command cmd = session_.next(step);
        if (cmd == cpl::Command::stop) return false;
        if (cmd == cpl::Command::write)
        {
            // LAMMPS writes a restart file: the fields of this time go with it (written already if
            // LAMMPS asked for that with the step)
            if (lastWritten_ != runTime_.timeIndex())
            {
                recordDemStep(step);
                runTime_.writeNow();
                lastWritten_ = runTime_.timeIndex();
            }
            MPI_Barrier(MPI_COMM_WORLD);   // every CFD rank has written
            session_.send_ack(runTime_.value(), step);
            continue;
        }
        step_ = step;
        std::fill(exchangeValues_.begin(), exchangeValues_.end(), 0.0);
        // A step advances the time first, so that alpha's old level is the previous exchange's
        // (ddt(alpha) in the continuity equation).
        advance_ = cmd == cpl::Command::step;
        if (advance_)
        {
            // LAMMPS asks for the fields after this step (its run ends, or a restart file is
            // written): the step becomes a write time, so that everything written only at write
            // times is written with it (meanVelocityForce's gradient, the function objects'
            // averages).
            if (session_.write_requested()) runTime_.writeOnce();
            ++runTime_;
            ++steps_;
            if (step != step0_ + steps_*setup_.steps_per_exchange || runTime_.deltaTValue() != dtCfd)
            {
                FatalErrorInFunction
                    << "the fluid's steps left the DEM side's: CFD step " << steps_ << " (time "
                    << runTime_.value() << ", step " << runTime_.deltaTValue() << ") at DEM step "
                    << label(step) << ", expected DEM step " << label(step0_ + steps_*setup_.steps_per_exchange)
                    << " and a step of " << dtCfd << exit(FatalError);
            }
            Info<< "Time = " << runTime_.timeName() << "  (DEM step " << label(step) << ")" << nl << endl;
        }
        return true;
    }
}


void Foam::demCoupling::receive()
{
    particles_.reset(session_.receive_particles());
    double t0 = MPI_Wtime();
    for (label k = 0; k < particles_.size(); k++)
    {
        const scalar rad = particles_.radius(k);
        scalar clearance;
        const label c = locator_->locateParticle
        (
            particles_.id(k),
            particles_.wrap(particles_.position(k) + 1e-9*rad*particleLocator::tieBreak),
            clearance
        );
        particles_.setCell(k, c, clearance);
    }
    voidFraction_->deposit(particles_, locator_());
    const double t1 = MPI_Wtime();
    tLocate_ += t1 - t0;   // the sub-points' search is most of it: counted as locating
    t0 = t1;
    voidFraction_->correct(particles_, twoWay());
    tAlpha_ += MPI_Wtime() - t0;
    voidFraction_->report();

    if (twoWay())
    {
        alpha_.primitiveFieldRef() = voidFraction_->alpha().primitiveField();
        alpha_.correctBoundaryConditions();
        if (!alphaHistory_)
        {
            // The particles were there before this start: ddt(alpha) starts at zero instead of
            // taking them as created in one step (backward: 0.5 phi/dt), and the fluid's flux
            // carries them.
            alpha_.oldTime() = alpha_;
            alpha_.oldTime().oldTime() = alpha_;
            alphaPhi_ = fvc::interpolate(alpha_)*phi_;
            alphaHistory_ = true;
        }
    }
    // Lagged scheme: the particles get the field they find now, before this step, and the DEM
    // side runs its next interval while the fluid steps (one CFD step of lag).
    sentFirst_ = setup_.lagged && advance_;
    if (sentFirst_) sendSamples(U_);
}


void Foam::demCoupling::startStep()
{
    momentum_->correct
    (
        U_, voidFraction_->force(), voidFraction_->dragCoeff(), voidFraction_->alpha(), setup_.rho_f,
        setup_.steps_per_exchange*setup_.dt_dem, twoWay()
    );
    sourceStart_ = momentum_->sourceAt(U_, setup_.rho_f);
    tStep_ = MPI_Wtime();
}


void Foam::demCoupling::finishStep()
{
    const Foam::vector sourceEnd = momentum_->sourceAt(U_, setup_.rho_f);
    for (int d = 0; d < 3; d++) exchangeValues_[7 + d] = sourceEnd[d];
    if (twoWay())
    {
        // dt rho_f sum((1 - alpha) grad(p) V), the impulse of the pressure gradient on the
        // particles' volume. Model A gives -alpha grad p to the fluid and nothing to the particles
        // (the paper's eq. 7), so this is what total momentum gains besides the exchange
        // (sum(grad(p) V) = 0 in a closed periodic box).
        const volVectorField gradp(fvc::grad(p_));
        pressureImpulse_ += setup_.rho_f*mesh_.time().deltaTValue()
            *gSum((1.0 - alpha_.primitiveField())*gradp.primitiveField()*mesh_.V().field());
    }
    recordDemStep(step_);
    // Written when LAMMPS asks (the last step of its run, a restart file) or at the controlDict's
    // write times; the function objects then write their output of this step too (field averages
    // at the end of a run). The loop does not go through Time::run(), which would run them.
    const double tw = MPI_Wtime();
    runTime_.write();
    if (runTime_.writeTime())
    {
        lastWritten_ = runTime_.timeIndex();
        Info<< "jkrflow coupling: the fields of time " << runTime_.timeName() << " written"
            << (session_.write_requested() ? " (LAMMPS's run end or restart file)" : "")
            << " in " << MPI_Wtime() - tw << " s" << endl;
    }
    runTime_.functionObjects().execute();
    tSolve_ += MPI_Wtime() - tStep_;
}


void Foam::demCoupling::checkCourant(const scalar CoNum, const scalar maxCo)
{
    if (CoNum > maxCo && CoNum > 1.25*CoWarned_)
    {
        CoWarned_ = CoNum;
        WarningInFunction
            << "Courant number " << CoNum << " at DEM step " << label(step_) << " (time "
            << runTime_.value() << ") exceeds maxCo " << maxCo << " of system/controlDict:"
            << " reduce fix cfd/couple's every or the DEM time step (warned again only above "
            << 1.25*CoNum << ")" << endl;
    }
}


void Foam::demCoupling::sendSamples(const volVectorField& U)
{
    const double t0 = MPI_Wtime();
    const label n = particles_.size();
    List<Foam::vector> u(n, Foam::vector::zero), omega(n, Foam::vector::zero);
    sampler_->sample(U, particles_, setup_.vorticity != 0, u, omega);
    const int S = cpl::sample_width;
    const volScalarField& alpha = voidFraction_->alpha();
    std::vector<double> out(std::size_t(n)*S, 0.0);
    for (label k = 0; k < n; k++)
    {
        const label c = particles_.cell(k);
        if (c < 0) continue;
        double* s = &out[std::size_t(k)*S];
        s[cpl::s_found] = 1.0;
        for (int d = 0; d < 3; d++)
        {
            s[cpl::s_ux + d] = u[k][d];
            s[cpl::s_wx + d] = omega[k][d];
        }
        s[cpl::s_alpha] = alpha[c];
    }
    tSample_ += MPI_Wtime() - t0;
    session_.send_samples(out);
    if (waitFirst_ < 0)
    {
        // The first exchange builds the search tree and the addressing: timings start after it.
        waitFirst_ = session_.timings().wait;
        tLocate_ = tAlpha_ = tSample_ = 0;
    }
}


void Foam::demCoupling::send()
{
    // jkrflow.dat's columns after the log's fluid integrals: sum(ddt(alpha) V), p at pRefCell, the
    // particles' source at U^n (3), CFD steps of this start, max K dt, the source at U^n+1 (3:
    // what the momentum equation took)
    if (advance_)
    {
        exchangeValues_[0] = gSum(fvc::ddt(alpha_)().primitiveField()*mesh_.V());
        for (int d = 0; d < 3; d++) exchangeValues_[2 + d] = sourceStart_[d];
        exchangeValues_[6] = gMax(momentum_->implicitCoeff().primitiveField())*runTime_.deltaTValue();
    }
    const label refCell = p_.needReference() ? pRefCell_ : -1;
    exchangeValues_[1] =
        returnReduce(refCell >= 0 && refCell < mesh_.nCells() ? p_[refCell] : 0.0, sumOp<scalar>());
    exchangeValues_[5] = steps_;
    if (!sentFirst_)
    {
        // Lagged, an interval's field is the one before the last step, also for a sample between
        // steps (a LAMMPS run after another, or from a restart file, with U's old level read
        // back): a split or continued run gets what the unsplit one did.
        const bool previous = setup_.lagged && (steps_ > 0 || (setup_.restarted && U_.nOldTimes() > 0));
        if (setup_.lagged && setup_.restarted && steps_ == 0 && !previous && !laggedWarned_)
        {
            laggedWarned_ = true;
            WarningInFunction
                << "scheme lagged: no U_0 (U's old level) in the restart time's folder (Euler keeps"
                << " none): the first interval sees the field of the restart time, not the one before"
                << " (the continued run differs from the unsplit one by one CFD step of lag)" << endl;
        }
        sendSamples(previous ? U_.oldTime() : U_);
    }
    log_->execute();
    log_->write();
}


void Foam::demCoupling::end()
{
    const std::int64_t last = step0_ + steps_*setup_.steps_per_exchange;
    if (lastWritten_ != runTime_.timeIndex())
    {
        recordDemStep(last);
        const double tw = MPI_Wtime();
        runTime_.writeNow();
        Info<< "jkrflow coupling: the fields of time " << runTime_.timeName()
            << " written (the end) in " << MPI_Wtime() - tw << " s" << endl;
    }
    log_->end();
    // The fields are on disk on every CFD rank: LAMMPS may disconnect now.
    MPI_Barrier(MPI_COMM_WORLD);
    session_.send_ack(runTime_.value(), last);
}


Foam::FixedList<double, 5> Foam::demCoupling::phaseTimes() const
{
    FixedList<double, 5> t;
    t[0] = session_.timings().wait - max(waitFirst_, 0.0);
    t[1] = tLocate_;
    t[2] = tAlpha_;
    t[3] = tSolve_;
    t[4] = tSample_;
    return t;
}
