// Pressure corrector (PISO step of the PIMPLE loop) for the continuity equation with the fluid
// volume fraction, ddt(alpha) + div(alpha phi) = 0: U = HbyA - rAU alpha grad p, so the
// alpha-weighted face flux is alpha_f phiHbyA - (alpha^2 rAU)_f snGrad p |Sf|. The time-derivative
// flux correction carries alpha_f: rAU holds 1/alpha of ddt(alpha U)'s diagonal (as in DPMFoam).
// With alpha = 1 (standalone, one-way) this is pimpleFoam's corrector, bit for bit.
const surfaceScalarField alphaf(fvc::interpolate(alpha));
volScalarField rAU(1.0/UEqn.A());
volVectorField HbyA(constrainHbyA(rAU*UEqn.H(), U, p));
surfaceScalarField phiHbyA
(
    "phiHbyA",
    fvc::flux(HbyA) + alphaf*fvc::interpolate(rAU)*fvc::ddtCorr(U, phi)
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

const volScalarField alpha2RAtU("alpha2RAtU", alpha*alphaRAtU);

// The volume the particles take from the fluid, ddt(alpha). In a closed domain (p needs a
// reference: the periodic pipe) its integral must vanish for the pressure equation to have a
// solution; it does to round-off while the mesh holds every particle's whole volume, but not when
// alpha is floored at alphaMin or particles are created or lost. That net rate is then spread
// over the volume instead of being dumped into pRefCell (it shows in the continuity errors and
// as column 14 of jkrflow.dat).
volScalarField ddtAlpha("ddtAlpha", fvc::ddt(alpha));
if (alphaVaries && p.needReference())
{
    ddtAlpha -= dimensionedScalar("mean", dimless/dimTime, gSum(ddtAlpha.primitiveField()*mesh.V())/gSum(mesh.V()));
}

while (pimple.correctNonOrthogonal())
{
    fvScalarMatrix pEqn
    (
        fvm::laplacian(alpha2RAtU, p) == fvc::div(alphaf*phiHbyA) + ddtAlpha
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
