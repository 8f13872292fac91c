/*---------------------------------------------------------------------------*\
    explicitMomentumCoupling: -sum(F) (see explicitMomentumCoupling.H).
\*---------------------------------------------------------------------------*/

#include "explicitMomentumCoupling.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
    defineTypeNameAndDebug(explicitMomentumCoupling, 0);
    addToRunTimeSelectionTable(momentumCoupling, explicitMomentumCoupling, dictionary);
}


Foam::explicitMomentumCoupling::explicitMomentumCoupling(const fvMesh& mesh, const dictionary&)
:
    momentumCoupling(mesh),
    warned_(false)
{}


void Foam::explicitMomentumCoupling::update
(
    const volVectorField&,
    const volVectorField& fParticles,
    const volScalarField& kParticles,
    const volScalarField& alphaParticles,
    const scalar rho,
    const scalar dt
)
{
    vectorField& S = S_.primitiveFieldRef();
    const vectorField& f = fParticles.primitiveField();   // force on particles per volume
    const scalarField& k = kParticles.primitiveField();   // their drag coefficients per volume
    forAll(S, c)
    {
        S[c] = -f[c]/rho;
    }
    // U relaxes towards particles held in place at K/alpha_f per unit time (the momentum equation
    // is in alpha_f U), so with Euler in time a step of K dt/alpha_f above 1 overshoots and above 2
    // diverges (free particles that follow the fluid within the step are gentler: this is the
    // safe bound)
    const scalar worst = gMax(k/alphaParticles.primitiveField())/rho*dt;
    if (worst > 1 && !warned_)
    {
        warned_ = true;
        WarningInFunction
            << "explicit momentum coupling: the CFD step times the particles' relaxation rate K/alpha_f"
            << " reaches " << worst << " (> 1) in a cell: the exchange oscillates and diverges near 2."
            << " Use momentumCoupling implicit (constant/demCouplingProperties) or a smaller CFD step"
            << " (fix cfd/couple every)." << endl;
    }
}
