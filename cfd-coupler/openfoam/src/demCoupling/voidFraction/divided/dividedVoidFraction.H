/*---------------------------------------------------------------------------*\
Class
    Foam::dividedVoidFraction

Description
    volumeFraction divided (the default, the paper's): each particle's volume,
    force and drag coefficient split over 29 equal sub-volumes (Zhao & Shan
    2013, Powder Technol. 239: its centre, and on two shells the 6 axis points
    and 8 diagonal points), each in the cell its point lies in, so that a
    particle near a face or a wall loads the cells it overlaps. A sphere
    clear of its cell's face planes goes whole into that cell without a
    search; otherwise only the planes it reaches can put a point elsewhere.
    Sub-points outside the whole mesh (beyond a wall) go to the centre's cell.

SourceFiles
    dividedVoidFraction.C

\*---------------------------------------------------------------------------*/

#ifndef dividedVoidFraction_H
#define dividedVoidFraction_H

#include "voidFraction.H"

#include <utility>
#include <vector>

namespace Foam
{

class dividedVoidFraction
:
    public voidFraction
{
    //- The sub-points' offsets from the centre, in radii
    std::vector<Foam::vector> offsets_;

    //- The sub-volumes of each particle that this rank holds
    std::vector<int> found_;

    //- The face planes a sphere reaches (scratch)
    std::vector<std::pair<Foam::vector, scalar>> near_;

protected:

    virtual void depositParticles(const demParticles& particles, const particleLocator& locator);

    //- A particle's sub-points that no rank holds go to its centre's cell (the ranks that hold
    //  part of a particle exchange their counts)
    virtual void completeDeposits(const demParticles& particles);

public:

    //- Runtime type information
    TypeName("divided");

    dividedVoidFraction(const fvMesh& mesh, const dictionary& dict);

    virtual ~dividedVoidFraction() = default;
};

} // End namespace Foam

#endif
