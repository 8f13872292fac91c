/*---------------------------------------------------------------------------*\
Class
    Foam::implicitMomentumCoupling

Description
    momentumCoupling implicit (the default, the paper's): -sum(F) - K (U - U^n)
    per cell, K = sum(k)/(rho_f V) from the particles' interval-averaged drag
    coefficients (F_drag = k (u_f - v)), taken implicitly in U. At the
    velocity U^n the step starts from the source is exactly -sum(F), in F's
    own direction (lift included); K is the cell's physical drag rate, bounded
    also where the cell's slip vanishes, and the full rate of particles held
    in place. Stable for any CFD step; momentum is conserved to
    K (U^n+1 - U^n) dt per step.

SourceFiles
    implicitMomentumCoupling.C

\*---------------------------------------------------------------------------*/

#ifndef implicitMomentumCoupling_H
#define implicitMomentumCoupling_H

#include "momentumCoupling.H"

namespace Foam
{

class implicitMomentumCoupling
:
    public momentumCoupling
{
protected:

    virtual void update
    (
        const volVectorField& U,
        const volVectorField& f,
        const volScalarField& k,
        const volScalarField& alphaParticles,
        const scalar rho,
        const scalar dt
    );

public:

    //- Runtime type information
    TypeName("implicit");

    implicitMomentumCoupling(const fvMesh& mesh, const dictionary& dict);

    virtual ~implicitMomentumCoupling() = default;
};

} // End namespace Foam

#endif
