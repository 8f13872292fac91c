/*---------------------------------------------------------------------------*\
Application
    lesDemFoam

Description
    The LES side of jkrflow: a transient incompressible solver (PIMPLE) for
    the carrier flow of a CFD-DEM run, with run-time selected turbulence
    (WALE LES for the pipe) and fvOptions (meanVelocityForce drives the
    periodic pipe).

    This version solves the single-phase equations
        ddt(U) + div(phi, U) - div(nuEff dev2(grad U)) = -grad(p) + S_U
        div(U) = 0
    on a static mesh. The particle volume fraction and the momentum exchange
    with LAMMPS (spawned over MPI, cfd-coupler/) are added by the coupling
    issue; with no particles the two-phase equations reduce to these.

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "singlePhaseTransportModel.H"
#include "turbulentTransportModel.H"
#include "pimpleControl.H"
#include "fvOptions.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

int main(int argc, char *argv[])
{
    argList::addNote
    (
        "LES of the carrier flow of a jkrflow CFD-DEM run"
        " (incompressible, PIMPLE, run-time selectable turbulence and fvOptions)."
    );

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

    Info<< "\nStarting time loop\n" << endl;

    while (runTime.run())
    {
        #include "readTimeControls.H"
        #include "CourantNo.H"
        #include "setDeltaT.H"

        ++runTime;

        Info<< "Time = " << runTime.timeName() << nl << endl;

        while (pimple.loop())
        {
            #include "UEqn.H"

            while (pimple.correct())
            {
                #include "pEqn.H"
            }

            if (pimple.turbCorr())
            {
                laminarTransport.correct();
                turbulence->correct();
            }
        }

        runTime.write();
        runTime.printExecutionTime(Info);
    }

    Info<< "End\n" << endl;

    return 0;
}

// ************************************************************************* //
