/*---------------------------------------------------------------------------*\
    implicitMomentumCoupling: -sum(F) - K (U - U^n) (see implicitMomentumCoupling.H).
\*---------------------------------------------------------------------------*/

#include "implicitMomentumCoupling.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
    defineTypeNameAndDebug(implicitMomentumCoupling, 0);
    addToRunTimeSelectionTable(momentumCoupling, implicitMomentumCoupling, dictionary);
}


Foam::implicitMomentumCoupling::implicitMomentumCoupling(const fvMesh& mesh, const dictionary&)
:
    momentumCoupling(mesh)
{}


void Foam::implicitMomentumCoupling::update
(
    const volVectorField& U,
    const volVectorField& fParticles,
    const volScalarField& kParticles,
    const volScalarField&,
    const scalar rho,
    const scalar
)
{
    vectorField& S = S_.primitiveFieldRef();
    scalarField& K = K_.primitiveFieldRef();
    const vectorField& f = fParticles.primitiveField();   // force on particles per volume
    const scalarField& k = kParticles.primitiveField();   // their drag coefficients per volume
    // The fluid's drag relaxation rate K = sum(k)/(rho_f V): the physical one, bounded by the
    // drag law (no division by a slip that may vanish); the full rate at which particles held
    // in place take the fluid's momentum (free ones that follow the fluid within the step take
    // less, but a smaller K would make the exchange with held ones unstable).
    forAll(S, c)
    {
        // S - K U = -f/rho at the current U (U^n): the whole force, in its own direction; K U^n+1
        // relaxes the change over the step implicitly
        const scalar Kc = k[c]/rho;
        K[c] = Kc;
        S[c] = Kc*U[c] - f[c]/rho;
    }
}
