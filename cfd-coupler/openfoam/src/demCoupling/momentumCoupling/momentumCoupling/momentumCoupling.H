/*---------------------------------------------------------------------------*\
Class
    Foam::momentumCoupling

Description
    The particles' momentum source in the fluid's momentum equation, per unit
    fluid mass, S_p = S - K U (S explicit, K >= 0 taken implicitly in U), from
    the particles' interval-averaged forces and drag coefficients per volume
    (voidFraction). SU(U) gives it as a matrix, as DPMFoam's cloud SU does:
    \verbatim
        fvm::ddt(alpha, U) + ... == fvOptions(U) + particles.SU(U)
    \endverbatim
    Run-time selected by the keyword momentumCoupling of
    constant/demCouplingProperties:
    \verbatim
    momentumCoupling implicit;   // the default, the paper's; or explicit
    \endverbatim
    Standalone (no particles) the source is zero: an explicitMomentumCoupling
    that is never corrected.

SourceFiles
    momentumCoupling.C
    momentumCouplingNew.C

\*---------------------------------------------------------------------------*/

#ifndef momentumCoupling_H
#define momentumCoupling_H

#include "fvCFD.H"
#include "runTimeSelectionTables.H"

namespace Foam
{

class momentumCoupling
{
protected:

    const fvMesh& mesh_;

    //- S and K of S - K U
    volVectorField S_;
    volScalarField K_;

    //- Set S_ and K_ (zero on entry) from the particles' force f and drag coefficient k per
    //  volume; alphaParticles: their alpha_f; rho: the fluid density; dt: the CFD step
    virtual void update
    (
        const volVectorField& U,
        const volVectorField& f,
        const volScalarField& k,
        const volScalarField& alphaParticles,
        const scalar rho,
        const scalar dt
    ) = 0;

public:

    //- Runtime type information
    TypeName("momentumCoupling");

    declareRunTimeSelectionTable
    (
        autoPtr,
        momentumCoupling,
        dictionary,
        (const fvMesh& mesh, const dictionary& dict),
        (mesh, dict)
    );

    //- A zero source
    explicit momentumCoupling(const fvMesh& mesh);

    //- The type named by `momentumCoupling` in dict (default implicit)
    static autoPtr<momentumCoupling> New(const fvMesh& mesh, const dictionary& dict);

    virtual ~momentumCoupling() = default;

    //- The source of this exchange's particles at the current U (U^n); twoWay false: zero
    void correct
    (
        const volVectorField& U,
        const volVectorField& f,
        const volScalarField& k,
        const volScalarField& alphaParticles,
        const scalar rho,
        const scalar dt,
        const bool twoWay
    );

    //- The source as a matrix for U's equation: S - fvm::Sp(K, U)
    tmp<fvVectorMatrix> SU(const volVectorField& U) const;

    //- rho sum((S - K U) V) at the U given (at U^n: minus the particles' interval-averaged force)
    Foam::vector sourceAt(const volVectorField& U, const scalar rho) const;

    const volVectorField& explicitPart() const { return S_; }
    const volScalarField& implicitCoeff() const { return K_; }

    //- Its settings, for the solver's echo ("; key value" each)
    virtual void writeSettings(Ostream& os) const;
};

} // End namespace Foam

#endif
