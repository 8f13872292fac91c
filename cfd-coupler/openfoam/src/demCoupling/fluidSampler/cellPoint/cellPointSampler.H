/*---------------------------------------------------------------------------*\
Class
    Foam::cellPointSampler

Description
    fluidSampler cellPoint (the default): the cell-point interpolation of u
    and curl(u) in the tet (cell centre, three vertices of a face) that holds
    the particle's centre (cellFacePlanes::tetWeights). The point values are
    inverse-distance averages of the cells around each point (of the wall
    faces on walls), summed over every coupled copy of the point with syncTools
    (v1912's volPointInterpolation is wrong at points shared by a
    processorCyclic and another cyclic patch: up to 20x off in a test field).

    constant/demCouplingProperties:
    \verbatim
    sampling local;   // the default; or full
    \endverbatim
    local: the point values only at the particles' tet vertices (and the
    coupled points some rank needs), and the vorticity 2 skew(grad U) only at
    the cells they read, with the same face sums in the same order as
    fvc::curl(U) with the Gauss linear gradient: the same numbers as full
    (tested), which computes every point and fvc::curl(U) on the whole mesh.
    Another curl(U) gradient scheme or a constraint patch (symmetry, wedge)
    makes it sample the whole mesh, with a warning naming the cause.

SourceFiles
    cellPointSampler.C

\*---------------------------------------------------------------------------*/

#ifndef cellPointSampler_H
#define cellPointSampler_H

#include "fluidSampler.H"
#include "cellFacePlanes.H"

namespace Foam
{

class cellPointSampler
:
    public fluidSampler
{
    const cellFacePlanes& planes_;

    //- sampling local (else full)
    bool localSampling_;

    //- The point values' sources (cells, or nCells + boundary face index) and weights, built once,
    //  compressed: point p's are [pointStart_[p], pointStart_[p + 1]) of pointSource_ and
    //  pointWeight_ (one block each, so that a sweep over points reads memory in order)
    mutable labelList pointStart_;
    mutable labelList pointSource_;
    mutable scalarList pointWeight_;
    void buildPointWeights() const;

    //- Local sampling's state: the coupled points, the point values (zero outside a sampling),
    //  the points needed, and the vorticity of the cells read (slot per cell)
    mutable labelList coupledPoints_;
    mutable vectorField pointU_, pointW_;
    mutable boolList pointNeeded_;
    mutable labelList cellSlot_;
    mutable DynamicList<Foam::vector> cellW_;
    mutable DynamicList<label> cellsTouched_;

    //- The whole mesh's point values of psi (collective)
    template<class Type>
    tmp<Field<Type>> pointValues(const GeometricField<Type, fvPatchField, volMesh>& psi) const;

    //- The vorticity of cell c, evaluated once per sampling
    template<class Evaluator>
    const Foam::vector& cellVorticity(Evaluator& vorticity, label c) const;

    //- pointU_ and pointW_ at the points `needed` (which hold every coupled point any rank
    //  needs), synchronised
    template<class Evaluator>
    void localPointValues
    (
        const volVectorField& U,
        Evaluator& vorticity,
        const std::vector<label>& needed,
        const bool withVorticity
    ) const;

public:

    //- Runtime type information
    TypeName("cellPoint");

    cellPointSampler(const fvMesh& mesh, const dictionary& dict);

    virtual ~cellPointSampler() = default;

    virtual void sample
    (
        const volVectorField& U,
        const demParticles& particles,
        const bool withVorticity,
        List<Foam::vector>& u,
        List<Foam::vector>& omega
    ) const;

    virtual void writeSettings(Ostream& os) const;
};

} // End namespace Foam

#endif
