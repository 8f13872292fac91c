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
    step of N DEM steps per exchange through the coupling library
    (libjkrflowDemCoupling: demCoupling.H): it receives the particles, builds
    alpha_f and the particles' momentum source S_p, advances, and sends the
    fluid samples back; endTime is then LAMMPS's to decide. alpha = alpha_f in
    two-way coupling; one-way and standalone (no -coupled), alpha = 1 and it
    is a plain PIMPLE LES solver (pimpleFoam, bit for bit).

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "singlePhaseTransportModel.H"
#include "turbulentTransportModel.H"
#include "pimpleControl.H"
#include "fvOptions.H"
#include "processorCyclicPolyPatch.H"
#include "demCoupling.H"
#include "demCouplingTools.H"
#include "explicitMomentumCoupling.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

int main(int argc, char *argv[])
{
    demCouplingTools::reuseHeapBlocks();

    argList::addNote
    (
        "LES of the carrier flow of a jkrflow CFD-DEM run"
        " (incompressible, PIMPLE, run-time selectable turbulence and fvOptions)."
    );
    argList::addBoolOption("coupled", "started by LAMMPS's fix cfd/couple: exchange with it");

    demCouplingConnection connection(argc, argv);
    const bool coupled = connection.coupled();

    #include "setRootCaseLists.H"

    // Shake hands and take the DEM side's setup before reading the case: from then on the DEM side
    // watches this process, so a case that fails to read ends the LAMMPS run at once; and a DEM
    // run that continues from a restart file names the time this solver must start from.
    connection.connect(args);
    autoPtr<Time> runTimePtr(connection.createTime(args));
    Time& runTime = runTimePtr();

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
        scalar disconnectTimeout = 0;
        {
            const dimensionedScalar nu("nu", dimViscosity, laminarTransport);
            demCoupling coupling
            (
                connection, runTime, mesh, nu, U, p, pRefCell, alpha, alphaPhi, phi, alphaHistory
            );
            const momentumCoupling& particles = coupling.momentum();
            alphaVaries = coupling.twoWay();
            continuityCorrection = coupling.continuityCorrection();

            Info<< "\nStarting the coupled time loop\n" << endl;
            runTime.functionObjects().start();
            try
            {
                while (coupling.loop())
                {
                    coupling.receive();
                    if (coupling.stepping())
                    {
                        coupling.startStep();
                        #include "fluidStep.H"
                        coupling.finishStep();
                        runTime.printExecutionTime(Info);

                        #include "CourantNo.H"
                        coupling.checkCourant(CoNum, maxCo);
                    }
                    coupling.send();
                }
                runTime.functionObjects().end();
                coupling.end();
            }
            catch (const std::exception& e)
            {
                FatalErrorInFunction << e.what() << exit(FatalError);
            }
            disconnectTimeout = coupling.disconnectTimeout();
        }
        // The coupling, which refers to the session, ends before the connection ends the session
        connection.close(disconnectTimeout);
        Info<< "End\n" << endl;
        return 0;
    }

    // Standalone: no particles, their momentum source is zero (the same terms as coupled)
    const explicitMomentumCoupling particles(mesh, dictionary::null);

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
