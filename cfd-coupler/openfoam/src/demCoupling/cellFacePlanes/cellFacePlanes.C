/*---------------------------------------------------------------------------*\
    cellFacePlanes: the cells' face planes, packed (see cellFacePlanes.H).
\*---------------------------------------------------------------------------*/

#include "cellFacePlanes.H"

namespace Foam
{
    defineTypeNameAndDebug(cellFacePlanes, 0);
}


Foam::cellFacePlanes::cellFacePlanes(const polyMesh& mesh)
:
    MeshObject<polyMesh, Foam::GeometricMeshObject, cellFacePlanes>(mesh),
    start_(mesh.nCells() + 1, 0)
{
    const vectorField& Sf = mesh.faceAreas();
    const vectorField& Cf = mesh.faceCentres();
    const labelList& own = mesh.faceOwner();
    const labelList& nei = mesh.faceNeighbour();
    const cellList& cells = mesh.cells();
    planes_.reserve(6*mesh.nCells());
    forAll(cells, c)
    {
        for (const label f : cells[c])
        {
            const bool owner = own[f] == c;
            const Foam::vector n = (owner ? 1.0 : -1.0)*Sf[f]/mag(Sf[f]);
            const label next = mesh.isInternalFace(f) ? (owner ? nei[f] : own[f]) : -1;
            planes_.push_back(plane{n, n & Cf[f], next, f});
        }
        start_[c + 1] = label(planes_.size());
    }
}


Foam::label Foam::cellFacePlanes::walk(const point& p, label c, scalar& clearance) const
{
    for (int it = 0; it < 64 && c >= 0; it++)
    {
        const plane* worst = nullptr;
        scalar beyond = -GREAT;   // the largest signed distance beyond a face plane
        for (label k = start_[c]; k < start_[c + 1]; k++)
        {
            const scalar d = (planes_[k].n & p) - planes_[k].offset;
            if (d > beyond)
            {
                beyond = d;
                worst = &planes_[k];
            }
        }
        if (beyond <= 0)
        {
            clearance = -beyond;
            return c;
        }
        c = worst->next;
    }
    return -1;
}


void Foam::cellFacePlanes::reached
(
    const point& p,
    label c,
    scalar r,
    std::vector<std::pair<Foam::vector, scalar>>& out
) const
{
    out.clear();
    for (label k = start_[c]; k < start_[c + 1]; k++)
    {
        const scalar d = (planes_[k].n & p) - planes_[k].offset;
        if (d > -r) out.emplace_back(planes_[k].n, d);
    }
}


void Foam::cellFacePlanes::tetWeights(const point& p, label c, scalar w[4], label v[3]) const
{
    const point& cc = mesh_.cellCentres()[c];
    const Foam::vector x = p - cc;
    // The face the ray from the centre through p leaves by: the largest (n & x)/h, h the
    // centre's distance to the face plane.
    label exit = -1;
    scalar best = -GREAT;
    for (label k = start_[c]; k < start_[c + 1]; k++)
    {
        const scalar h = planes_[k].offset - (planes_[k].n & cc);
        const scalar s = (planes_[k].n & x)/max(h, VSMALL);
        if (s > best)
        {
            best = s;
            exit = planes_[k].face;
        }
    }
    // Of the face's fan triangles (first vertex, i, i + 1) the one whose tet holds p best (the
    // largest smallest barycentric weight; all >= 0 inside, slightly negative on a warped face).
    const face& f = mesh_.faces()[exit];
    const pointField& P = mesh_.points();
    const Foam::vector e0 = P[f[0]] - cc;
    scalar bestMin = -GREAT;
    for (label i = 1; i + 1 < f.size(); i++)
    {
        const Foam::vector e1 = P[f[i]] - cc, e2 = P[f[i + 1]] - cc;
        const scalar det = e0 & (e1 ^ e2);
        if (mag(det) < VSMALL) continue;
        const scalar l0 = (x & (e1 ^ e2))/det, l1 = (e0 & (x ^ e2))/det, l2 = (e0 & (e1 ^ x))/det;
        const scalar lc = 1 - l0 - l1 - l2;
        const scalar m = min(min(lc, l0), min(l1, l2));
        if (m > bestMin)
        {
            bestMin = m;
            w[0] = lc;
            w[1] = l0;
            w[2] = l1;
            w[3] = l2;
            v[0] = f[0];
            v[1] = f[i];
            v[2] = f[i + 1];
        }
        if (m >= 0) break;
    }
    if (bestMin == -GREAT)
    {
        // A degenerate face (no triangle with volume): the cell value alone.
        w[0] = 1;
        w[1] = w[2] = w[3] = 0;
        v[0] = v[1] = v[2] = f[0];
    }
}
