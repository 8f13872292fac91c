/*---------------------------------------------------------------------------*\
Class
    Foam::faceWalkLocator

Description
    particleLocator faceWalk (the default): from the seed cell, cross the face
    whose plane the point lies farthest beyond until it is inside every plane
    (cellFacePlanes::walk), with an octree search (meshSearch) when there is
    no seed or the walk stops at a cyclic or processor boundary (the point is
    another rank's, or a wrapped image). A particle moves a fraction of a cell
    between exchanges, so most walks take zero or one crossing.

SourceFiles
    faceWalkLocator.C

\*---------------------------------------------------------------------------*/

#ifndef faceWalkLocator_H
#define faceWalkLocator_H

#include "particleLocator.H"
#include "cellFacePlanes.H"
#include "meshSearch.H"

namespace Foam
{

class faceWalkLocator
:
    public particleLocator
{
    meshSearch search_;
    const cellFacePlanes& planes_;

public:

    //- Runtime type information
    TypeName("faceWalk");

    faceWalkLocator(const fvMesh& mesh, const dictionary& dict);

    virtual ~faceWalkLocator() = default;

    virtual label locate(const point& p, const label seed, scalar& clearance) const;

    virtual void reached
    (
        const point& p,
        const label c,
        const scalar r,
        std::vector<std::pair<Foam::vector, scalar>>& out
    ) const;
};

} // End namespace Foam

#endif
