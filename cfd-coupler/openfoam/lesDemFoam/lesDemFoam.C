/*---------------------------------------------------------------------------*\
Application
    lesDemFoam

Description
    The LES side of jkrflow: a transient incompressible solver (PIMPLE) for
    the carrier flow of a CFD-DEM run, with run-time selected turbulence
    (WALE LES for the pipe) and fvOptions (meanVelocityForce drives the
    periodic pipe).

    It solves the paper's eqs. 1-2 (model A) for the fluid volume fraction
    alpha and the fluid velocity U on a static mesh:
        ddt(alpha) + div(alpha phi) = 0
        ddt(alpha U) + div(alpha phi U) - div(alpha nuEff (grad U + dev2 grad U^T))
            = -alpha grad(p) + S_U + S_p
    Started by LAMMPS's fix cfd/couple (option -coupled), it runs one time
    step of N DEM steps per exchange: it receives the particles, builds alpha_f
    from their divided volumes and the particles' momentum source S_p,
    advances, and sends the fluid samples back (demCoupling.H); endTime is
    then LAMMPS's to decide. alpha = alpha_f in two-way coupling; one-way and
    standalone (no -coupled), alpha = 1 and it is a plain PIMPLE LES solver
    (pimpleFoam, bit for bit).

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "singlePhaseTransportModel.H"
#include "turbulentTransportModel.H"
#include "pimpleControl.H"
#include "fvOptions.H"
#include "demCoupling.H"
#include "IFstream.H"
#include "processorCyclicPolyPatch.H"

#include "jkrflow/coupler/intercomm.h"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <malloc.h>
#include <memory>
#include <regex>
#include <sstream>

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace
{

// A field of a big mesh is tens of MB (a vector field of 2.45M cells: 59 MB). glibc serves each
// block above 32 MB with its own mmap and unmaps it when freed, so every temporary field of every
// step is page-faulted in and zeroed again by the kernel: on the paper's 4.9M-cell mesh, 2 ranks,
// a step took 37-42 s instead of 9 (cfd-coupler/openfoam/README.md). Kept in the heap, never
// trimmed and grown 256 MB at a time, the blocks are reused; the numbers are the same.
// JKRFLOW_SYSTEM_MALLOC=1 keeps glibc's defaults (or whatever MALLOC_* variables say).
void reuseHeapBlocks()
{
    const char* keep = std::getenv("JKRFLOW_SYSTEM_MALLOC");
    if (keep && *keep && std::strcmp(keep, "0") != 0) return;
    mallopt(M_MMAP_MAX, 0);
    mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
    mallopt(M_TOP_PAD, 256 << 20);
}

} // namespace

int main(int argc, char *argv[])
{
    reuseHeapBlocks();

    argList::addNote
    (
        "LES of the carrier flow of a jkrflow CFD-DEM run"
        " (incompressible, PIMPLE, run-time selectable turbulence and fvOptions)."
    );
    argList::addBoolOption("coupled", "started by LAMMPS's fix cfd/couple: exchange with it");

    // Coupled, MPI must be up to reach the parent: with -parallel OpenFOAM starts it, without
    // (one CFD rank) this solver does.
    bool coupled = false, parallel = false, ownMpi = false;
    for (int i = 1; i < argc; i++)
    {
        coupled = coupled || std::strcmp(argv[i], "-coupled") == 0;
        parallel = parallel || std::strcmp(argv[i], "-parallel") == 0;
    }
    if (coupled && !parallel)
    {
        MPI_Init(&argc, &argv);
        ownMpi = true;
    }

    #include "setRootCaseLists.H"

    // Shake hands and take the DEM side's setup before reading the case: from then on the DEM side
    // watches this process, so a case that fails to read (a missing field, a bad dictionary) ends
    // the LAMMPS run at once; and a DEM run that continues from a restart file names the time this
    // solver must start from.
    MPI_Comm inter = MPI_COMM_NULL;
    std::unique_ptr<jkrflow::coupler::CfdSession> session;
    jkrflow::coupler::Setup setup;
    if (coupled)
    {
        try
        {
            inter = jkrflow::coupler::parent_intercomm();
            jkrflow::coupler::handshake(inter, MPI_COMM_WORLD, jkrflow::coupler::Role::cfd, 300.0);
            session.reset(new jkrflow::coupler::CfdSession(inter, MPI_COMM_WORLD, 300.0));
            setup = session->receive_setup();
        }
        catch (const std::exception& e)
        {
            FatalErrorInFunction << e.what() << exit(FatalError);
        }
    }

    #include "createCoupledTime.H"
    #include "createMesh.H"
    #include "createPimpleControl.H"

    // A decomposition that cuts a periodic pair (processorCyclic patches) does not give the serial
    // solution with this OpenFOAM: on the pipe, 6 PISO steps differed from serial by 1e-2 of the
    // velocity fluctuations, with a net continuity error at every step whatever the pressure
    // tolerance (split across the cross-section instead, they agree to round-off).
    {
        label cut = 0;
        forAll(mesh.boundaryMesh(), patchi)
        {
            if (isA<processorCyclicPolyPatch>(mesh.boundaryMesh()[patchi]))
            {
                cut += mesh.boundaryMesh()[patchi].size();
            }
        }
        reduce(cut, sumOp<label>());
        if (cut > 0)
        {
            WarningInFunction
                << "the decomposition cuts a periodic (cyclic) pair: " << cut << " processorCyclic faces."
                << " OpenFOAM v1912 then differs from the serial solution (by 1e-2 of the velocity"
                << " fluctuations after 6 steps on jkrflow's pipe); keep each cyclic pair on one rank"
                << " (decomposeParDict: cut the directions that are not periodic; jkrflow's pipe cases do)"
                << endl;
        }
    }
    #include "createTimeControls.H"
    #include "createFields.H"
    #include "initContinuityErrs.H"
    #include "CourantNo.H"
    #include "setInitialDeltaT.H"

    turbulence->validate();

    if (coupled)
    {
        #include "couplingState.H"
        const dimensionedScalar nu("nu", dimViscosity, laminarTransport);
        demCoupling coupling(mesh, nu, *session, setup, startError);
        const bool twoWay = setup.two_way;
        alphaVaries = twoWay;
        continuityCorrection = twoWay && coupling.continuityCorrection();
        // alpha's stored levels are this run's only if the DEM side continues the run they were
        // written with; otherwise (a fresh DEM start) they are set at the first exchange.
        alphaHistory = alphaHistory && twoWay && setup.restarted;
        if (!twoWay)
        {
            alpha = dimensionedScalar("one", dimless, 1.0);
            alpha.oldTime() = alpha;
            alpha.oldTime().oldTime() = alpha;
            alpha.writeOpt() = IOobject::NO_WRITE;
            alphaPhi = phi;   // (built from a two-way run's alphaf, if the start time has one)
        }

        // The fluid's clock is the DEM side's: the step is exactly N DEM steps. No adjustment to
        // write times (adjustableRunTime would change it) and no Courant control (adjustTimeStep).
        const scalar dtCfd = setup.steps_per_exchange*setup.dt_dem;
        runTime.setDeltaT(dtCfd, false);
        runTime.setEndTime(GREAT);
        if (adjustTimeStep)
        {
            Info<< "jkrflow coupling: adjustTimeStep is ignored: the CFD step is every N DEM steps" << nl;
        }
        const std::int64_t step0 = setup.step;
        label steps = 0;
        scalar CoWarned = 0;
        label lastWritten = -1;   // the time index last written
        bool laggedWarned = false;

        Info<< "\nStarting the coupled time loop\n" << endl;
        // The loop does not go through Time::run(), which drives the function objects (field
        // averages, probes): they are started, executed after each step and ended here.
        runTime.functionObjects().start();
        double tSolve = 0.0;
        try
        {
            for (;;)
            {
                std::int64_t step = 0;
                const jkrflow::coupler::Command cmd = coupling.next(step);
                if (cmd == jkrflow::coupler::Command::stop) break;
                if (cmd == jkrflow::coupler::Command::write)
                {
                    // LAMMPS writes a restart file: the fields of this time go with it (written
                    // already if LAMMPS asked for that with the step)
                    if (lastWritten != runTime.timeIndex())
                    {
                        recordDemStep(step);
                        runTime.writeNow();
                        lastWritten = runTime.timeIndex();
                    }
                    MPI_Barrier(MPI_COMM_WORLD);   // every CFD rank has written
                    session->send_ack(runTime.value(), step);
                    continue;
                }
                // A step advances the time first, so that alpha's old level is the previous
                // exchange's (ddt(alpha) in the continuity equation).
                const bool advance = cmd == jkrflow::coupler::Command::step;
                if (advance)
                {
                    // LAMMPS asks for the fields after this step (its run ends, or a restart file
                    // is written): the step becomes a write time, so that everything written only
                    // at write times is written with it (meanVelocityForce's gradient, the
                    // function objects' averages).
                    if (session->write_requested()) runTime.writeOnce();
                    ++runTime;
                    ++steps;
                    if (step != step0 + steps*setup.steps_per_exchange || runTime.deltaTValue() != dtCfd)
                    {
                        FatalErrorInFunction
                            << "the fluid's steps left the DEM side's: CFD step " << steps << " (time "
                            << runTime.value() << ", step " << runTime.deltaTValue() << ") at DEM step "
                            << label(step) << ", expected DEM step " << label(step0 + steps*setup.steps_per_exchange)
                            << " and a step of " << dtCfd << exit(FatalError);
                    }
                    Info<< "Time = " << runTime.timeName() << "  (DEM step " << label(step) << ")" << nl << endl;
                }
                coupling.receive();
                if (twoWay)
                {
                    alpha.primitiveFieldRef() = coupling.alpha().primitiveField();
                    alpha.correctBoundaryConditions();
                    if (!alphaHistory)
                    {
                        // The particles were there before this start: ddt(alpha) starts at zero
                        // instead of taking them as created in one step (backward: 0.5 phi/dt),
                        // and the fluid's flux carries them.
                        alpha.oldTime() = alpha;
                        alpha.oldTime().oldTime() = alpha;
                        alphaPhi = fvc::interpolate(alpha)*phi;
                        alphaHistory = true;
                    }
                }
                // Lagged scheme: the particles get the field they find now, before this step, and the
                // DEM side runs its next interval while the fluid steps (one CFD step of lag).
                const bool sendFirst = setup.lagged && advance;
                if (sendFirst) coupling.send(U);
                // jkrflow.dat's columns after demCoupling::log's: sum(ddt(alpha) V), p at pRefCell,
                // the particles' source at U^n (3), CFD steps of this start, max K dt, the source
                // at U^n+1 (3: what the momentum equation took)
                std::vector<double> extra(10, 0.0);
                if (advance)
                {
                    coupling.sources(U, particleSource, particleK);
                    const Foam::vector src = coupling.sourceAt(U, particleSource, particleK);
                    const double t0 = MPI_Wtime();
                    #include "fluidStep.H"
                    const Foam::vector srcEnd = coupling.sourceAt(U, particleSource, particleK);
                    for (int d = 0; d < 3; d++) extra[7 + d] = srcEnd[d];
                    if (twoWay) coupling.addPressureImpulse(alpha, p);
                    recordDemStep(step);
                    // Written when LAMMPS asks (the last step of its run, a restart file) or at the
                    // controlDict's write times; the function objects then write their output of
                    // this step too (field averages at the end of a run).
                    const double tw = MPI_Wtime();
                    runTime.write();
                    if (runTime.writeTime())
                    {
                        lastWritten = runTime.timeIndex();
                        Info<< "jkrflow coupling: the fields of time " << runTime.timeName() << " written"
                            << (session->write_requested() ? " (LAMMPS's run end or restart file)" : "")
                            << " in " << MPI_Wtime() - tw << " s" << endl;
                    }
                    runTime.functionObjects().execute();
                    tSolve += MPI_Wtime() - t0;
                    runTime.printExecutionTime(Info);

                    #include "CourantNo.H"
                    if (CoNum > maxCo && CoNum > 1.25*CoWarned)
                    {
                        CoWarned = CoNum;
                        WarningInFunction
                            << "Courant number " << CoNum << " at DEM step " << label(step) << " (time "
                            << runTime.value() << ") exceeds maxCo " << maxCo << " of system/controlDict:"
                            << " reduce fix cfd/couple's every or the DEM time step (warned again only above "
                            << 1.25*CoNum << ")" << endl;
                    }
                    extra[0] = gSum(fvc::ddt(alpha)().primitiveField()*mesh.V());
                    for (int d = 0; d < 3; d++) extra[2 + d] = src[d];
                    extra[6] = gMax(particleK.primitiveField())*runTime.deltaTValue();
                }
                const label refCell = p.needReference() ? pRefCell : -1;
                extra[1] = returnReduce(refCell >= 0 && refCell < mesh.nCells() ? p[refCell] : 0.0, sumOp<scalar>());
                extra[5] = steps;
                if (!sendFirst)
                {
                    // Lagged, an interval's field is the one before the last step, also for a sample
                    // between steps (a LAMMPS run after another, or from a restart file, with U's old
                    // level read back): a split or continued run gets what the unsplit one did.
                    const bool previous = setup.lagged && (steps > 0 || (setup.restarted && U.nOldTimes() > 0));
                    if (setup.lagged && setup.restarted && steps == 0 && !previous && !laggedWarned)
                    {
                        laggedWarned = true;
                        WarningInFunction
                            << "scheme lagged: no U_0 (U's old level) in the restart time's folder (Euler keeps"
                            << " none): the first interval sees the field of the restart time, not the one before"
                            << " (the continued run differs from the unsplit one by one CFD step of lag)" << endl;
                    }
                    coupling.send(previous ? U.oldTime() : U);
                }
                coupling.log(step, U, extra);
            }
            runTime.functionObjects().end();
            if (lastWritten != runTime.timeIndex())
            {
                recordDemStep(step0 + steps*setup.steps_per_exchange);
                const double tw = MPI_Wtime();
                runTime.writeNow();
                Info<< "jkrflow coupling: the fields of time " << runTime.timeName()
                    << " written (the end) in " << MPI_Wtime() - tw << " s" << endl;
            }
            coupling.writeTimings(tSolve);
            // The fields are on disk on every CFD rank: LAMMPS may disconnect now.
            MPI_Barrier(MPI_COMM_WORLD);
            session->send_ack(runTime.value(), step0 + steps*setup.steps_per_exchange);
        }
        catch (const std::exception& e)
        {
            FatalErrorInFunction << e.what() << exit(FatalError);
        }
        session.reset();
        jkrflow::coupler::disconnect(inter);
        Info<< "End\n" << endl;
        if (ownMpi) MPI_Finalize();
        return 0;
    }

    Info<< "\nStarting time loop\n" << endl;

    while (runTime.run())
    {
        #include "readTimeControls.H"
        #include "CourantNo.H"
        #include "setDeltaT.H"

        ++runTime;

        Info<< "Time = " << runTime.timeName() << nl << endl;

        #include "fluidStep.H"

        runTime.write();
        runTime.printExecutionTime(Info);
    }

    Info<< "End\n" << endl;

    return 0;
}

// ************************************************************************* //
