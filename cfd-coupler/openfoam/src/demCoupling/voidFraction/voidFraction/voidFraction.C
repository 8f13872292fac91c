/*---------------------------------------------------------------------------*\
    voidFraction: the particles' fields on the mesh (see voidFraction.H).
\*---------------------------------------------------------------------------*/

#include "voidFraction.H"

#include <cmath>

namespace Foam
{
    defineTypeNameAndDebug(voidFraction, 0);
    defineRunTimeSelectionTable(voidFraction, dictionary);
}


Foam::voidFraction::voidFraction(const fvMesh& mesh, const dictionary& dict)
:
    mesh_(mesh),
    alphaMin_(dict.lookupOrDefault<scalar>("alphaMin", 0.05)),
    smoothing_(mesh, dict),
    alpha_
    (
        IOobject("alphaDem", mesh.time().timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
        mesh,
        dimensionedScalar("one", dimless, 1.0),
        zeroGradientFvPatchScalarField::typeName
    ),
    fParticles_
    (
        IOobject("fParticles", mesh.time().timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
        mesh,
        dimensionedVector("zero", dimensionSet(1, -2, -2, 0, 0), Foam::vector::zero)
    ),
    kParticles_
    (
        IOobject("kParticles", mesh.time().timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
        mesh,
        dimensionedScalar("zero", dimensionSet(1, -3, -1, 0, 0), 0.0)
    ),
    larger_(0),
    warnedLarge_(false),
    floored_(0)
{
    if (!(alphaMin_ > 0 && alphaMin_ < 1))
    {
        FatalIOErrorInFunction(dict) << "alphaMin " << alphaMin_ << " must be in (0, 1)" << exit(FatalIOError);
    }
}


void Foam::voidFraction::completeDeposits(const demParticles&)
{}


void Foam::voidFraction::deposit(const demParticles& particles, const particleLocator& locator)
{
    Vp_.setSize(mesh_.nCells());
    Vp_ = 0.0;
    Kp_.setSize(mesh_.nCells());
    Kp_ = 0.0;
    Fp_.setSize(mesh_.nCells());
    Fp_ = Foam::vector::zero;
    larger_ = 0;
    const scalarField& Vcell = mesh_.V().field();
    for (label k = 0; k < particles.size(); k++)
    {
        const label c0 = particles.cell(k);
        const double rad = particles.radius(k);
        const double vSub = 4.0/3.0*M_PI*rad*rad*rad/nShares;
        if (c0 >= 0 && nShares*vSub > Vcell[c0]) larger_++;
    }
    depositParticles(particles, locator);
}


void Foam::voidFraction::correct(const demParticles& particles, const bool twoWay)
{
    completeDeposits(particles);
    scalarField& Vp = Vp_;
    scalarField& Kp = Kp_;
    vectorField& Fp = Fp_;
    const scalarField& V = mesh_.V().field();
    if (smoothing_.active())
    {
        // Per volume, spread by the filter (each integral kept), back to per cell
        Vp /= V;
        smoothing_.smooth(Vp, true);
        Vp *= V;
        if (twoWay)   // one-way: the fluid takes no source, nothing else to spread
        {
            Kp /= V;
            smoothing_.smooth(Kp, true);
            Kp *= V;
            for (direction d = 0; d < 3; d++)
            {
                scalarField Fd(Fp.component(d)/V);
                smoothing_.smooth(Fd, false);
                Fp.replace(d, Fd*V);
            }
        }
    }
    scalarField& a = alpha_.primitiveFieldRef();
    label floored = 0;
    forAll(a, c)
    {
        a[c] = 1.0 - Vp[c]/V[c];
        if (a[c] < alphaMin_)
        {
            a[c] = alphaMin_;
            floored++;
        }
    }
    floored_ = floored;
    alpha_.correctBoundaryConditions();
    fParticles_.primitiveFieldRef() = Fp/V;
    fParticles_.correctBoundaryConditions();
    kParticles_.primitiveFieldRef() = Kp/V;
    kParticles_.correctBoundaryConditions();
}


void Foam::voidFraction::report()
{
    label floored = floored_;
    reduce(floored, sumOp<label>());
    if (floored)
    {
        WarningInFunction << floored << " cells with alpha_f below " << alphaMin_ << " floored to it" << endl;
    }
    if (!warnedLarge_ && !smoothing_.active())
    {
        label larger = larger_;
        reduce(larger, sumOp<label>());
        if (larger)
        {
            warnedLarge_ = true;
            WarningInFunction << larger << " particles are larger than the cells that hold their centres: their"
                << " divided volume fills those cells, alpha_f there falls well below 1 and the drag law raises"
                << " their drag (a lone particle's, several times). Spread it with"
                << " smoothing { width W; } in constant/demCouplingProperties, W ~ 5 particle diameters"
                << " (cfd-coupler/openfoam/README.md, Smoothing). Warned once." << endl;
        }
    }
}


Foam::scalar Foam::voidFraction::particleVolume() const
{
    return gSum((1.0 - alpha_.primitiveField())*mesh_.V().field());
}


void Foam::voidFraction::writeSettings(Ostream& os) const
{
    os  << "; volumeFraction " << type() << "; alphaMin " << alphaMin_ << "; smoothing { width "
        << smoothing_.width() << "; steps " << smoothing_.steps() << "; tolerance " << smoothing_.tolerance()
        << "; }" << (smoothing_.active() ? "" : " (width 0: off)");
}
