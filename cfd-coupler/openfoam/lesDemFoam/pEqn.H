// Pressure corrector (PISO step of the PIMPLE loop) for the continuity equation with the fluid
// volume fraction, ddt(alpha) + div(alpha phi) = 0: U = HbyA - rAU alpha grad p, so the
// alpha-weighted face flux is alpha_f phiHbyA - (alpha^2 rAU)_f snGrad p |Sf|. With alpha = 1
// (standalone, one-way) this is pimpleFoam's corrector, bit for bit.
volScalarField rAU(1.0/UEqn.A());
volVectorField HbyA(constrainHbyA(rAU*UEqn.H(), U, p));
surfaceScalarField phiHbyA
(
    "phiHbyA",
    fvc::flux(HbyA) + fvc::interpolate(rAU)*fvc::ddtCorr(U, phi)
);

if (p.needReference())
{
    adjustPhi(phiHbyA, U, p);
}

tmp<volScalarField> rAtU(rAU);

if (pimple.consistent())
{
    rAtU = 1.0/max(1.0/rAU - UEqn.H1(), 0.1/rAU);
    phiHbyA += fvc::interpolate(alpha*(rAtU() - rAU))*fvc::snGrad(p)*mesh.magSf();
    HbyA -= (rAU - rAtU())*alpha*fvc::grad(p);
}

if (pimple.nCorrPISO() <= 1)
{
    tUEqn.clear();
}

// Keep the pressure boundary conditions consistent with the flux (alpha rAtU: the coefficient
// of snGrad p in the face flux phi).
const volScalarField alphaRAtU("alphaRAtU", alpha*rAtU());
constrainPressure(p, U, phiHbyA, alphaRAtU);

const surfaceScalarField alphaf(fvc::interpolate(alpha));
const volScalarField alpha2RAtU("alpha2RAtU", alpha*alphaRAtU);

while (pimple.correctNonOrthogonal())
{
    fvScalarMatrix pEqn
    (
        fvm::laplacian(alpha2RAtU, p) == fvc::div(alphaf*phiHbyA) + fvc::ddt(alpha)
    );

    pEqn.setReference(pRefCell, pRefValue);
    pEqn.solve(mesh.solver(p.select(pimple.finalInnerIter())));

    if (pimple.finalNonOrthogonalIter())
    {
        alphaPhi = alphaf*phiHbyA - pEqn.flux();
        phi = alphaPhi/alphaf;
    }
}

#include "alphaContinuityErrs.H"

p.relax();

U = HbyA - alphaRAtU*fvc::grad(p);
U.correctBoundaryConditions();
fvOptions.correct(U);
