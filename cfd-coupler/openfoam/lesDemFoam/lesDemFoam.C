/*---------------------------------------------------------------------------*\
Application
    lesDemFoam

Description
    The LES side of jkrflow: a transient incompressible solver (PIMPLE) for
    the carrier flow of a CFD-DEM run, with run-time selected turbulence
    (WALE LES for the pipe) and fvOptions (meanVelocityForce drives the
    periodic pipe).

    It solves the single-phase equations
        ddt(U) + div(phi, U) - div(nuEff dev2(grad U)) = -grad(p) + S_U + S_p
        div(U) = 0
    on a static mesh. Started by LAMMPS's fix cfd/couple (option -coupled), it
    runs one time step of N DEM steps per exchange: it receives the particles,
    builds the fluid volume fraction alpha_f (written, not yet in the
    equations) and the particles' momentum source S_p, advances, and sends the
    fluid samples back (demCoupling.H); endTime is then LAMMPS's to decide.
    Standalone (no -coupled) it is a plain PIMPLE LES solver.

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
        MPI_Comm inter = MPI_COMM_NULL;
        try
        {
            inter = jkrflow::coupler::parent_intercomm();
            jkrflow::coupler::handshake(inter, MPI_COMM_WORLD, jkrflow::coupler::Role::cfd, 300.0);
        }
        catch (const std::exception& e)
        {
            FatalErrorInFunction << e.what() << exit(FatalError);
        }
        const dimensionedScalar nu("nu", dimViscosity, laminarTransport);
        demCoupling coupling(mesh, nu, inter);
        runTime.setDeltaT(coupling.setup().steps_per_exchange*coupling.setup().dt_dem);
        runTime.setEndTime(GREAT);
        Info<< "\nStarting the coupled time loop\n" << endl;
        double tSolve = 0.0;
        try
        {
            for (;;)
            {
                std::int64_t step = 0;
                const jkrflow::coupler::Command cmd = coupling.next(step);
                if (cmd == jkrflow::coupler::Command::stop) break;
                coupling.receive();
                if (cmd == jkrflow::coupler::Command::step)
                {
                    coupling.sources(U, particleSource, particleK);
                    const double t0 = MPI_Wtime();
                    ++runTime;
                    Info<< "Time = " << runTime.timeName() << "  (DEM step " << label(step) << ")" << nl << endl;
                    #include "fluidStep.H"
                    runTime.write();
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
