/*---------------------------------------------------------------------------*\
Class
    Foam::fluidSampler

Description
    The fluid sample at each particle held here: the velocity u and the
    vorticity curl(u) at its centre (fix fluid/force's drag, lift and torque
    read them). Run-time selected by the keyword fluidSampler of
    constant/demCouplingProperties:
    \verbatim
    fluidSampler cellPoint;   // the default
    \endverbatim

SourceFiles
    fluidSampler.C
    fluidSamplerNew.C

\*---------------------------------------------------------------------------*/

#ifndef fluidSampler_H
#define fluidSampler_H

#include "fvCFD.H"
#include "runTimeSelectionTables.H"
#include "demParticles.H"

namespace Foam
{

class fluidSampler
{
protected:

    const fvMesh& mesh_;

public:

    //- Runtime type information
    TypeName("fluidSampler");

    declareRunTimeSelectionTable
    (
        autoPtr,
        fluidSampler,
        dictionary,
        (const fvMesh& mesh, const dictionary& dict),
        (mesh, dict)
    );

    explicit fluidSampler(const fvMesh& mesh);

    //- The type named by `fluidSampler` in dict (default cellPoint)
    static autoPtr<fluidSampler> New(const fvMesh& mesh, const dictionary& dict);

    virtual ~fluidSampler() = default;

    //- u and curl(u) of the field U at the particles held here (particles.cell(k) >= 0; the
    //  others' entries are left as they are); withVorticity false: no force on the DEM side reads
    //  the vorticity, which is then not computed (omega 0). Collective.
    virtual void sample
    (
        const volVectorField& U,
        const demParticles& particles,
        const bool withVorticity,
        List<Foam::vector>& u,
        List<Foam::vector>& omega
    ) const = 0;

    //- Its settings, for the solver's echo ("; key value" each)
    virtual void writeSettings(Ostream& os) const;
};

} // End namespace Foam

#endif
