/*---------------------------------------------------------------------------*\
Class
    Foam::cellFacePlanes

Description
    Every cell's face planes packed in one array (outward unit normal, offset,
    the cell across, the face): what locating a particle and the cell-point
    interpolation at it read, in cache order instead of through the mesh's
    cells(), faceAreas() and faceCentres() lists (the coupling's
    per-particle work must stay small against the DEM steps).

    A mesh object (cellFacePlanes::New(mesh)): the locator and the sampler
    share one copy (hundreds of MB on the paper's mesh), built at first use and
    cleared when the mesh moves. They hold it by reference, which is valid for
    lesDemFoam's static mesh; a moving mesh would have them call New(mesh)
    again after each move.

    walk() crosses, from a seed cell, the face whose plane the point lies
    farthest beyond until the point is inside every plane (exact for planar
    faces); tetWeights() gives the cell-point interpolation weights: the tet
    (cell centre, three vertices of the face the ray from the centre leaves
    through, the face fanned from its first vertex) that holds the point.

SourceFiles
    cellFacePlanes.C

\*---------------------------------------------------------------------------*/

#ifndef cellFacePlanes_H
#define cellFacePlanes_H

#include "polyMesh.H"
#include "MeshObject.H"

#include <utility>
#include <vector>

namespace Foam
{

class cellFacePlanes
:
    public MeshObject<polyMesh, GeometricMeshObject, cellFacePlanes>
{
    struct plane
    {
        Foam::vector n;    // outward unit normal
        scalar offset;     // n & x <= offset inside
        label next;        // the cell across (-1: a boundary face)
        label face;
    };

    std::vector<label> start_;
    std::vector<plane> planes_;

public:

    //- Runtime type information (the mesh object's name)
    TypeName("cellFacePlanes");

    explicit cellFacePlanes(const polyMesh& mesh);

    virtual ~cellFacePlanes() = default;

    //- The cell holding p reached by walking from cell c, or -1 (the walk reached a boundary or
    //  did not settle: another rank's cell, or a wrapped image); `clearance` gets the distance
    //  from p to the nearest face plane of that cell
    label walk(const point& p, label c, scalar& clearance) const;

    //- The face planes of cell c that the sphere (p, r) reaches: their normals and p's signed
    //  distances to them (> -r; < 0 inside). A point p + o with |o| < r is in c (by the planes,
    //  as walk() decides) iff d + (n & o) <= 0 for each of them.
    void reached(const point& p, label c, scalar r, std::vector<std::pair<Foam::vector, scalar>>& out) const;

    //- Cell-point weights at p in cell c: w[0] for the cell value and w[1..3] for the point
    //  values of the vertices v (point labels); they sum to 1
    void tetWeights(const point& p, label c, scalar w[4], label v[3]) const;
};

} // End namespace Foam

#endif
