Info<< "Reading field p\n" << endl;
volScalarField p
(
    IOobject("p", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);

Info<< "Reading field U\n" << endl;
volVectorField U
(
    IOobject("U", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);

#include "createPhi.H"

// The fluid volume fraction in the equations (paper eqs. 1-2): the particles' alpha_f in two-way
// coupling, set at each exchange (demCoupling::receive), and exactly 1 otherwise. Coupled, it is
// written with the fields (alphaf and its old level alphaf_0) and read back at a restart, so that
// ddt(alpha) of the first step after a restart is the unsplit run's. Its old-old level exists from
// the start (backward uses it from the first step).
volScalarField alpha
(
    IOobject
    (
        "alphaf", runTime.timeName(), mesh,
        coupled ? IOobject::READ_IF_PRESENT : IOobject::NO_READ,
        coupled ? IOobject::AUTO_WRITE : IOobject::NO_WRITE
    ),
    mesh,
    dimensionedScalar("one", dimless, 1.0),
    zeroGradientFvPatchScalarField::typeName
);
// alpha's time levels hold particles (read from the start time, or set at the first exchange)
bool alphaHistory = alpha.nOldTimes() > 0;
alpha.oldTime().oldTime();
// alpha changes in time and space (two-way coupling: set once the setup is known), and the
// momentum predictor takes the continuity residual off its operator (UEqn.H)
bool alphaVaries = false;
bool continuityCorrection = false;

// The fluid's volume flux alpha_f phi (phi is the flux of U)
surfaceScalarField alphaPhi
(
    IOobject("alphaPhi", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
    fvc::interpolate(alpha)*phi
);

label pRefCell = 0;
scalar pRefValue = 0.0;
setRefCell(p, pimple.dict(), pRefCell, pRefValue);
mesh.setFluxRequired(p.name());

singlePhaseTransportModel laminarTransport(U, phi);

autoPtr<incompressible::turbulenceModel> turbulence
(
    incompressible::turbulenceModel::New(U, phi, laminarTransport)
);

#include "createFvOptions.H"
