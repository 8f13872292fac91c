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
// coupling, set at each exchange (lesDemFoam.C), and exactly 1 otherwise. Its old time levels are
// kept for ddt(alpha) from the first step on.
volScalarField alpha
(
    IOobject("alpha", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
    mesh,
    dimensionedScalar("one", dimless, 1.0),
    zeroGradientFvPatchScalarField::typeName
);
alpha.oldTime().oldTime();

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

// The particles' momentum source per unit fluid mass, particleSource - particleK U (zero unless
// coupled two-way; particleK is the implicit coefficient of implicit momentum coupling).
volScalarField particleK
(
    IOobject("particleK", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
    mesh,
    dimensionedScalar("zero", dimless/dimTime, 0.0)
);
volVectorField particleSource
(
    IOobject("particleSource", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
    mesh,
    dimensionedVector("zero", dimAcceleration, Zero)
);
