/*---------------------------------------------------------------------------*\
    particleLocator: the particles' cells (see particleLocator.H).
\*---------------------------------------------------------------------------*/

#include "particleLocator.H"

namespace Foam
{
    defineTypeNameAndDebug(particleLocator, 0);
    defineRunTimeSelectionTable(particleLocator, dictionary);
}

const Foam::vector Foam::particleLocator::tieBreak(0.5377218, 0.2183311, 0.8142876);


Foam::particleLocator::particleLocator(const fvMesh& mesh)
:
    mesh_(mesh)
{}


Foam::label Foam::particleLocator::locateParticle(const long id, const point& p, scalar& clearance)
{
    label seed = -1;
    if (id >= 0 && id < long(lastCellById_.size()))
    {
        seed = lastCellById_[id];
    }
    else
    {
        const auto it = lastCell_.find(id);
        if (it != lastCell_.end()) seed = it->second;
    }
    const label c = locate(p, seed < mesh_.nCells() ? seed : -1, clearance);
    if (c < 0) return c;
    if (id >= 0 && id < denseIds)
    {
        if (id >= long(lastCellById_.size())) lastCellById_.resize(std::size_t(id) + 1, -1);
        lastCellById_[id] = c;
    }
    else
    {
        lastCell_[id] = c;
    }
    return c;
}


void Foam::particleLocator::writeSettings(Ostream& os) const
{
    os  << "; particleLocator " << type();
}
