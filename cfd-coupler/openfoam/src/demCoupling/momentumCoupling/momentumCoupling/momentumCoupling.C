/*---------------------------------------------------------------------------*\
    momentumCoupling: the particles' momentum source (see momentumCoupling.H).
\*---------------------------------------------------------------------------*/

#include "momentumCoupling.H"

namespace Foam
{
    defineTypeNameAndDebug(momentumCoupling, 0);
    defineRunTimeSelectionTable(momentumCoupling, dictionary);
}


Foam::momentumCoupling::momentumCoupling(const fvMesh& mesh)
:
    mesh_(mesh),
    S_
    (
        IOobject("particleSource", mesh.time().timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
        mesh,
        dimensionedVector("zero", dimAcceleration, Zero)
    ),
    K_
    (
        IOobject("particleK", mesh.time().timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
        mesh,
        dimensionedScalar("zero", dimless/dimTime, 0.0)
    )
{}


void Foam::momentumCoupling::correct
(
    const volVectorField& U,
    const volVectorField& f,
    const volScalarField& k,
    const volScalarField& alphaParticles,
    const scalar rho,
    const scalar dt,
    const bool twoWay
)
{
    S_.primitiveFieldRef() = Foam::vector::zero;
    K_.primitiveFieldRef() = 0.0;
    if (twoWay) update(U, f, k, alphaParticles, rho, dt);
    S_.correctBoundaryConditions();
    K_.correctBoundaryConditions();
}


Foam::tmp<Foam::fvVectorMatrix> Foam::momentumCoupling::SU(const volVectorField& U) const
{
    // The terms of the momentum equation's right-hand side as before the library: the same
    // operations (a sum with a negated matrix is the difference, bit for bit)
    return S_ - fvm::Sp(K_, U);
}


Foam::vector Foam::momentumCoupling::sourceAt(const volVectorField& U, const scalar rho) const
{
    return rho*gSum((S_.primitiveField() - K_.primitiveField()*U.primitiveField())*mesh_.V().field());
}


void Foam::momentumCoupling::writeSettings(Ostream& os) const
{
    os  << "momentumCoupling " << type();
}
