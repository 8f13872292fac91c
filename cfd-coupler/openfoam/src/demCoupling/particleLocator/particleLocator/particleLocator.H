/*---------------------------------------------------------------------------*\
Class
    Foam::particleLocator

Description
    Finds the cell of each particle copy this rank received, and of the points
    of its divided volume (voidFraction). Run-time selected by the keyword
    particleLocator of constant/demCouplingProperties:
    \verbatim
    particleLocator faceWalk;   // the default
    \endverbatim

    Each particle's cell is remembered by ID and seeds its search at the next
    exchange (LAMMPS's IDs are dense: kept in a vector below denseIds, in a map
    above).

SourceFiles
    particleLocator.C
    particleLocatorNew.C

\*---------------------------------------------------------------------------*/

#ifndef particleLocator_H
#define particleLocator_H

#include "fvMesh.H"
#include "runTimeSelectionTables.H"

#include <unordered_map>
#include <utility>
#include <vector>

namespace Foam
{

class particleLocator
{
    //- Each particle's cell at the last exchange: by ID in a vector for LAMMPS's dense IDs
    //  (below denseIds), in a map for any others
    static constexpr long denseIds = 1L << 24;
    std::vector<label> lastCellById_;
    std::unordered_map<long, label> lastCell_;

protected:

    const fvMesh& mesh_;

public:

    //- Points are located after a tiny shift (1e-9 of the radius) in this fixed, irrational
    //  direction: a point exactly on a face (a sphere centred on a processor boundary, say) then
    //  has one cell on one rank, not one on each side, and no sub-volume is counted twice
    static const Foam::vector tieBreak;

    //- Runtime type information
    TypeName("particleLocator");

    declareRunTimeSelectionTable
    (
        autoPtr,
        particleLocator,
        dictionary,
        (const fvMesh& mesh, const dictionary& dict),
        (mesh, dict)
    );

    particleLocator(const fvMesh& mesh);

    //- The type named by `particleLocator` in dict (default faceWalk)
    static autoPtr<particleLocator> New(const fvMesh& mesh, const dictionary& dict);

    virtual ~particleLocator() = default;

    //- The cell of particle `id` at p (its shifted centre), searched from its cell at the last
    //  exchange, and remembered; -1: not on this rank. `clearance` as for locate.
    label locateParticle(const long id, const point& p, scalar& clearance);

    //- The cell holding p, searched from `seed` (-1: none), or -1; `clearance`: p's distance to
    //  the nearest face plane of that cell (negative: unknown)
    virtual label locate(const point& p, const label seed, scalar& clearance) const = 0;

    //- The face planes of cell c that the sphere (p, r) reaches: their normals and p's signed
    //  distances to them. A point p + o with |o| < r is in c, as locate decides, iff
    //  d + (n & o) <= 0 for each of them.
    virtual void reached
    (
        const point& p,
        const label c,
        const scalar r,
        std::vector<std::pair<Foam::vector, scalar>>& out
    ) const = 0;

    //- Its settings, for the solver's echo ("; key value" each)
    virtual void writeSettings(Ostream& os) const;
};

} // End namespace Foam

#endif
