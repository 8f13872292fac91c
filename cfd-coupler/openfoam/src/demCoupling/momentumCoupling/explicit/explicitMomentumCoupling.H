/*---------------------------------------------------------------------------*\
Class
    Foam::explicitMomentumCoupling

Description
    momentumCoupling explicit: the fluid takes exactly -sum(F) of its
    particles' interval-averaged forces (momentum conserved to round-off).
    The fluid then relaxes towards particles held in place at K/alpha_f
    explicitly: with Euler in time a CFD step of K dt/alpha_f above 1
    overshoots and above 2 diverges; it warns (once) above 1.

SourceFiles
    explicitMomentumCoupling.C

\*---------------------------------------------------------------------------*/

#ifndef explicitMomentumCoupling_H
#define explicitMomentumCoupling_H

#include "momentumCoupling.H"

namespace Foam
{

class explicitMomentumCoupling
:
    public momentumCoupling
{
    bool warned_;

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
    TypeName("explicit");

    explicitMomentumCoupling(const fvMesh& mesh, const dictionary& dict);

    virtual ~explicitMomentumCoupling() = default;
};

} // End namespace Foam

#endif
