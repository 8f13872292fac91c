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

#include "jkrflow/coupler/intercomm.h"

#include <cstring>

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

int main(int argc, char *argv[])
{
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

    // Shake hands before reading the case: from then on the DEM side watches this process, so a
    // case that fails to read (a missing field, a bad dictionary) ends the LAMMPS run at once.
    MPI_Comm inter = MPI_COMM_NULL;
    if (coupled)
    {
        try
        {
            inter = jkrflow::coupler::parent_intercomm();
            jkrflow::coupler::handshake(inter, MPI_COMM_WORLD, jkrflow::coupler::Role::cfd, 300.0);
        }
        catch (const std::exception& e)
        {
            FatalErrorInFunction << e.what() << exit(FatalError);
        }
    }

    #include "createTime.H"
    #include "createMesh.H"
    #include "createPimpleControl.H"
    #include "createTimeControls.H"
    #include "createFields.H"
    #include "initContinuityErrs.H"
    #include "CourantNo.H"
    #include "setInitialDeltaT.H"

    turbulence->validate();

    if (coupled)
    {
        const dimensionedScalar nu("nu", dimViscosity, laminarTransport);
        demCoupling coupling(mesh, nu, inter);
        runTime.setDeltaT(coupling.setup().steps_per_exchange*coupling.setup().dt_dem);
        runTime.setEndTime(GREAT);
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
                // A step advances the time first, so that alpha's old level is the previous
                // exchange's (ddt(alpha) in the continuity equation).
                const bool advance = cmd == jkrflow::coupler::Command::step;
                if (advance)
                {
                    ++runTime;
                    Info<< "Time = " << runTime.timeName() << "  (DEM step " << label(step) << ")" << nl << endl;
                }
                coupling.receive();
                if (coupling.setup().two_way)
                {
                    alpha.primitiveFieldRef() = coupling.alpha().primitiveField();
                    alpha.correctBoundaryConditions();
                }
                if (advance)
                {
                    coupling.sources(U, particleSource, particleK);
                    const double t0 = MPI_Wtime();
                    #include "fluidStep.H"
                    if (coupling.setup().two_way) coupling.addPressureImpulse(alpha, p);
                    runTime.write();
                    runTime.functionObjects().execute();
                    tSolve += MPI_Wtime() - t0;
                    runTime.printExecutionTime(Info);
                }
                coupling.send(U);
                coupling.log(step, U);
            }
        }
        catch (const std::exception& e)
        {
            FatalErrorInFunction << e.what() << exit(FatalError);
        }
        runTime.functionObjects().end();
        runTime.writeNow();
        coupling.writeTimings(tSolve);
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
