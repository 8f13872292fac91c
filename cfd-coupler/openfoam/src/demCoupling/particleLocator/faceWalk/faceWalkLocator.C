/*---------------------------------------------------------------------------*\
    faceWalkLocator: face-plane walk with an octree fallback (see faceWalkLocator.H).
\*---------------------------------------------------------------------------*/

#include "faceWalkLocator.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
    defineTypeNameAndDebug(faceWalkLocator, 0);
    addToRunTimeSelectionTable(particleLocator, faceWalkLocator, dictionary);
}


Foam::faceWalkLocator::faceWalkLocator(const fvMesh& mesh, const dictionary&)
:
    particleLocator(mesh),
    search_(mesh),
    planes_(cellFacePlanes::New(mesh))
{}


Foam::label Foam::faceWalkLocator::locate(const point& p, const label seed, scalar& clearance) const
{
    clearance = -1;
    label c = seed >= 0 ? planes_.walk(p, seed, clearance) : -1;
    if (c < 0)
    {
        c = search_.findCell(p, -1);
        if (c >= 0 && planes_.walk(p, c, clearance) != c) clearance = -1;
    }
    return c;
}


void Foam::faceWalkLocator::reached
(
    const point& p,
    const label c,
    const scalar r,
    std::vector<std::pair<Foam::vector, scalar>>& out
) const
{
    planes_.reached(p, c, r, out);
}
