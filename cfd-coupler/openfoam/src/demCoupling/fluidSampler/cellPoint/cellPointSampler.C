/*---------------------------------------------------------------------------*\
    cellPointSampler: cell-point interpolation of u and curl(u) (see cellPointSampler.H).
\*---------------------------------------------------------------------------*/

#include "cellPointSampler.H"
#include "addToRunTimeSelectionTable.H"
#include "emptyPolyPatch.H"
#include "syncTools.H"
#include "fvcCurl.H"

#include <algorithm>
#include <string>
#include <vector>

namespace Foam
{
    defineTypeNameAndDebug(cellPointSampler, 0);
    addToRunTimeSelectionTable(fluidSampler, cellPointSampler, dictionary);
}


Foam::cellPointSampler::cellPointSampler(const fvMesh& mesh, const dictionary& dict)
:
    fluidSampler(mesh),
    planes_(cellFacePlanes::New(mesh)),
    localSampling_(true)
{
    const word sampling = dict.lookupOrDefault<word>("sampling", "local");
    if (sampling != "local" && sampling != "full")
    {
        FatalIOErrorInFunction(dict) << "sampling " << sampling
            << " is not one of: local full" << exit(FatalIOError);
    }
    localSampling_ = sampling == "local";
    std::string whyFull;
    if (localSampling_)
    {
        // The local vorticity is the Gauss linear gradient's, with the wall correction of a plain
        // (extrapolated) boundary gradient: the pipe's. Another scheme, or a constraint patch
        // (symmetry, wedge: their gradient is transformed first), takes the whole-mesh path.
        ITstream& is = mesh.gradScheme("curl(U)");
        std::string scheme;
        for (const token& tok : static_cast<const tokenList&>(is))
        {
            OStringStream os;
            os << tok;
            scheme += (scheme.empty() ? "" : " ") + os.str();
        }
        is.rewind();
        if (scheme != "Gauss linear")
        {
            whyFull = "system/fvSchemes gives curl(U) the gradient scheme " + scheme
                + " (local sampling computes Gauss linear)";
        }
        for (const polyPatch& pp : mesh.boundaryMesh())
        {
            if (whyFull.empty() && !pp.coupled() && !isA<emptyPolyPatch>(pp) && polyPatch::constraintType(pp.type()))
            {
                whyFull = "patch " + pp.name() + " is of the constraint type " + pp.type()
                    + " (local sampling handles walls, patches and coupled patches)";
            }
        }
    }
    if (!whyFull.empty())
    {
        localSampling_ = false;
        WarningInFunction << "sampling local: " << whyFull.c_str() << ": sampling the whole mesh (sampling full)"
            << endl;
    }
}


void Foam::cellPointSampler::writeSettings(Ostream& os) const
{
    fluidSampler::writeSettings(os);
    os  << "; sampling " << (localSampling_ ? "local" : "full");
}


void Foam::cellPointSampler::buildPointWeights() const
{
    // Inverse-distance weights of the cells around each point, or of the faces of wall-type
    // patches for points on them; normalised by the sum over every coupled copy of the point.
    const pointField& P = mesh_.points();
    const vectorField& C = mesh_.C().primitiveField();
    const polyBoundaryMesh& patches = mesh_.boundaryMesh();
    boolList onWall(P.size(), false);
    forAll(patches, patchi)
    {
        const polyPatch& pp = patches[patchi];
        if (pp.coupled() || isA<emptyPolyPatch>(pp)) continue;
        for (const label p : pp.meshPoints()) onWall[p] = true;
    }
    syncTools::syncPointList(mesh_, onWall, orEqOp<bool>(), false);

    List<DynamicList<label>> from(P.size());
    List<DynamicList<scalar>> w(P.size());
    const label nCells = mesh_.nCells();
    forAll(patches, patchi)
    {
        const polyPatch& pp = patches[patchi];
        if (pp.coupled() || isA<emptyPolyPatch>(pp)) continue;
        forAll(pp, f)
        {
            for (const label p : pp[f])
            {
                from[p].append(nCells + pp.start() - mesh_.nInternalFaces() + f);   // a boundary face
                w[p].append(1.0/max(mag(P[p] - mesh_.faceCentres()[pp.start() + f]), VSMALL));
            }
        }
    }
    const labelListList& pointCells = mesh_.pointCells();
    forAll(P, p)
    {
        if (onWall[p]) continue;
        for (const label c : pointCells[p])
        {
            from[p].append(c);
            w[p].append(1.0/max(mag(P[p] - C[c]), VSMALL));
        }
    }
    scalarField wsum(P.size(), 0.0);
    forAll(P, p)
    {
        for (const scalar x : w[p]) wsum[p] += x;
    }
    syncTools::syncPointList(mesh_, wsum, plusEqOp<scalar>(), scalar(0));
    // Local sampling: the points of coupled patches (each rank adds its part of their values),
    // the point values (zero outside a sampling) and the marks it uses
    std::vector<bool> coupled(P.size(), false);
    forAll(patches, patchi)
    {
        if (!patches[patchi].coupled()) continue;
        for (const label p : patches[patchi].meshPoints()) coupled[p] = true;
    }
    DynamicList<label> onCoupled;
    forAll(P, p)
    {
        if (coupled[p]) onCoupled.append(p);
    }
    coupledPoints_.transfer(onCoupled);
    pointU_.setSize(P.size(), Foam::vector::zero);
    pointW_.setSize(P.size(), Foam::vector::zero);
    pointNeeded_.setSize(P.size(), false);
    cellSlot_.setSize(nCells, -1);
    pointStart_.setSize(P.size() + 1);
    label total = 0;
    forAll(P, p)
    {
        pointStart_[p] = total;
        total += from[p].size();
    }
    pointStart_[P.size()] = total;
    pointSource_.setSize(total);
    pointWeight_.setSize(total);
    forAll(P, p)
    {
        label i = pointStart_[p];
        forAll(from[p], k)
        {
            pointSource_[i] = from[p][k];
            pointWeight_[i] = w[p][k]/wsum[p];
            i++;
        }
    }
}


template<class Type>
Foam::tmp<Foam::Field<Type>> Foam::cellPointSampler::pointValues
(
    const GeometricField<Type, fvPatchField, volMesh>& psi
) const
{
    if (pointStart_.size() != mesh_.nPoints() + 1) buildPointWeights();
    const label nCells = mesh_.nCells();
    // Boundary values in one list, indexed like the boundary faces.
    Field<Type> bnd(mesh_.nFaces() - mesh_.nInternalFaces(), Zero);
    forAll(psi.boundaryField(), patchi)
    {
        const fvPatchField<Type>& pf = psi.boundaryField()[patchi];
        const label start = mesh_.boundaryMesh()[patchi].start() - mesh_.nInternalFaces();
        forAll(pf, f) bnd[start + f] = pf[f];
    }
    tmp<Field<Type>> tsum(new Field<Type>(mesh_.nPoints(), Zero));
    Field<Type>& sum = tsum.ref();
    forAll(sum, p)
    {
        for (label k = pointStart_[p]; k < pointStart_[p + 1]; k++)
        {
            const label s = pointSource_[k];
            sum[p] += pointWeight_[k]*(s < nCells ? psi[s] : bnd[s - nCells]);
        }
    }
    // Every coupled copy of a point (cyclic halves, processors, both at once) gets the sum of all.
    syncTools::syncPointList(mesh_, sum, plusEqOp<Type>(), Type(Zero));
    return tsum;
}


namespace
{

// The vorticity 2 *skew(grad U) with the Gauss linear gradient at chosen cells and wall faces:
// what fvc::curl(U) gives there with gradSchemes' default Gauss linear, the same face sums in the
// same order (gaussGrad: owner +Sf U_f, neighbour -Sf U_f in face order, then / V; wall faces:
// the owner's gradient with its normal part from the patch's snGrad), so the same numbers.
class gaussVorticity
{
    const Foam::fvMesh& mesh_;
    const Foam::volVectorField& U_;
    Foam::List<Foam::vectorField> neighbour_;   // coupled patches: patchNeighbourField
    Foam::List<Foam::vectorField> snGrad_;      // other patches: snGrad
    Foam::labelList faces_;

public:
    //- active false: nothing is evaluated (no vorticity is sampled)
    gaussVorticity(const Foam::fvMesh& mesh, const Foam::volVectorField& U, const bool active)
    :
        mesh_(mesh), U_(U), neighbour_(mesh.boundary().size()), snGrad_(mesh.boundary().size())
    {
        if (!active) return;
        forAll(U.boundaryField(), patchi)
        {
            const Foam::fvPatchVectorField& pf = U.boundaryField()[patchi];
            if (pf.coupled()) neighbour_[patchi] = pf.patchNeighbourField();
            else if (pf.size()) snGrad_[patchi] = pf.snGrad();
        }
    }

    Foam::tensor gradient(const Foam::label c)
    {
        using namespace Foam;
        faces_ = mesh_.cells()[c];
        Foam::sort(faces_);
        const surfaceScalarField& lambda = mesh_.weights();
        const labelUList& own = mesh_.owner();
        const labelUList& nei = mesh_.neighbour();
        tensor g(Zero);
        for (const label f : faces_)
        {
            if (f < mesh_.nInternalFaces())
            {
                const Foam::vector Uf = lambda[f]*(U_[own[f]] - U_[nei[f]]) + U_[nei[f]];
                const tensor SfUf = mesh_.Sf()[f]*Uf;
                if (own[f] == c) g += SfUf;
                else g -= SfUf;
                continue;
            }
            const label patchi = mesh_.boundaryMesh().whichPatch(f);
            const fvPatchVectorField& pf = U_.boundaryField()[patchi];
            if (!pf.size()) continue;   // empty
            const label i = f - mesh_.boundaryMesh()[patchi].start();
            const scalar w = lambda.boundaryField()[patchi][i];
            const Foam::vector Uf = pf.coupled() ? w*U_[c] + (1.0 - w)*neighbour_[patchi][i] : pf[i];
            g += mesh_.Sf().boundaryField()[patchi][i]*Uf;
        }
        return g/mesh_.V()[c];
    }

    Foam::vector cell(const Foam::label c) { return 2.0*(*Foam::skew(gradient(c))); }

    //- At face i of the non-coupled patch patchi
    Foam::vector face(const Foam::label patchi, const Foam::label i)
    {
        using namespace Foam;
        tensor g = gradient(mesh_.boundary()[patchi].faceCells()[i]);
        const Foam::vector n = mesh_.Sf().boundaryField()[patchi][i]/mesh_.magSf().boundaryField()[patchi][i];
        g += n*(snGrad_[patchi][i] - (n & g));
        return 2.0*(*skew(g));
    }
};

} // namespace


template<class Evaluator>
const Foam::vector& Foam::cellPointSampler::cellVorticity(Evaluator& vorticity, const label c) const
{
    if (cellSlot_[c] < 0)
    {
        cellSlot_[c] = cellW_.size();
        cellW_.append(vorticity.cell(c));
        cellsTouched_.append(c);
    }
    return cellW_[cellSlot_[c]];
}


template<class Evaluator>
void Foam::cellPointSampler::localPointValues
(
    const volVectorField& U,
    Evaluator& vorticity,
    const std::vector<label>& needed,
    const bool withVorticity
) const
{
    // Each point's sources: its cells, or the wall faces for points on a wall.
    const label nCells = mesh_.nCells();
    const label nInternal = mesh_.nInternalFaces();
    for (const label p : needed)
    {
        Foam::vector su(Zero), sw(Zero);
        for (label k = pointStart_[p]; k < pointStart_[p + 1]; k++)
        {
            const label s = pointSource_[k];
            const scalar w = pointWeight_[k];
            if (s < nCells)
            {
                su += w*U[s];
                if (withVorticity) sw += w*cellVorticity(vorticity, s);
                continue;
            }
            const label patchi = mesh_.boundaryMesh().whichPatch(nInternal + s - nCells);
            const label i = nInternal + s - nCells - mesh_.boundaryMesh()[patchi].start();
            su += w*U.boundaryField()[patchi][i];
            if (withVorticity) sw += w*vorticity.face(patchi, i);
        }
        pointU_[p] = su;
        pointW_[p] = sw;
    }
    // Every coupled copy of a point gets the sum of all: each rank has summed its part of every
    // coupled point that any rank needs (the others stay zero and unused).
    syncTools::syncPointList(mesh_, pointU_, plusEqOp<Foam::vector>(), Foam::vector(Zero));
    if (withVorticity) syncTools::syncPointList(mesh_, pointW_, plusEqOp<Foam::vector>(), Foam::vector(Zero));
}



void Foam::cellPointSampler::sample
(
    const volVectorField& U,
    const demParticles& particles,
    const bool withVorticity,
    List<Foam::vector>& u,
    List<Foam::vector>& omega
) const
{
    if (pointStart_.size() != mesh_.nPoints() + 1) buildPointWeights();
    const labelList& cells = particles.cells();
    // Each particle's tet (the cell centre and three vertices) and its weights
    const label n = cells.size();
    std::vector<scalar> w4(std::size_t(4)*n, 0.0);
    std::vector<label> v3(std::size_t(3)*n, -1);
    forAll(cells, k)
    {
        const label c = cells[k];
        if (c < 0) continue;
        planes_.tetWeights(particles.position(k), c, &w4[std::size_t(4)*k], &v3[std::size_t(3)*k]);
    }

    // The vorticity of each particle's cell, and the point values its tet reads (the vorticity
    // only when a force on the DEM side reads it: else the samples' is 0)
    std::vector<Foam::vector> cellW(n, Foam::vector::zero);
    std::vector<label> needed;
    tmp<vectorField> tpU, tpW;   // sampling full: the whole mesh's
    if (localSampling_)
    {
        // Point values at the tets' vertices only, and the vorticity of the cells they read: the
        // work scales with the particles, not with the mesh. A coupled point's value is the sum
        // of every copy's part, so a coupled point that any rank needs is needed on all of them:
        // the marks are synchronised first (an or over the coupled points).
        needed.reserve(v3.size());
        for (const label p : v3)
        {
            if (p < 0 || pointNeeded_[p]) continue;
            pointNeeded_[p] = true;
            needed.push_back(p);
        }
        std::vector<char> mine(coupledPoints_.size());
        forAll(coupledPoints_, i) mine[i] = pointNeeded_[coupledPoints_[i]];
        syncTools::syncPointList(mesh_, pointNeeded_, orEqOp<bool>(), false);
        forAll(coupledPoints_, i)
        {
            if (pointNeeded_[coupledPoints_[i]] && !mine[i]) needed.push_back(coupledPoints_[i]);
        }
        // In mesh order: neighbouring points read neighbouring cells (the particles' order would
        // jump across the mesh for every point; the values do not depend on the order)
        std::sort(needed.begin(), needed.end());
        gaussVorticity vorticity(mesh_, U, withVorticity);
        localPointValues(U, vorticity, needed, withVorticity);
        forAll(cells, k)
        {
            if (withVorticity && cells[k] >= 0) cellW[k] = cellVorticity(vorticity, cells[k]);
        }
    }
    else
    {
        // The whole mesh's point values (they communicate: syncTools) and fvc::curl(U), its
        // gradient scheme looked up as curl(U) also when U is U's old level (U_0, lagged)
        tpU = pointValues(U);
        if (withVorticity)
        {
            const volVectorField vorticity(2.0*(*skew(fvc::grad(U, "curl(U)"))));
            tpW = pointValues(vorticity);
            forAll(cells, k)
            {
                if (cells[k] >= 0) cellW[k] = vorticity[cells[k]];
            }
        }
    }
    const vectorField& pU = localSampling_ ? pointU_ : tpU();
    const vectorField& pW = localSampling_ || !withVorticity ? pointW_ : tpW();   // (pointW_ is zero then)
    forAll(cells, k)
    {
        const label c = cells[k];
        if (c < 0) continue;
        const scalar* w = &w4[std::size_t(4)*k];
        const label* v = &v3[std::size_t(3)*k];
        u[k] = w[0]*U[c] + w[1]*pU[v[0]] + w[2]*pU[v[1]] + w[3]*pU[v[2]];
        omega[k] = w[0]*cellW[k] + w[1]*pW[v[0]] + w[2]*pW[v[1]] + w[3]*pW[v[2]];
    }
    if (localSampling_)
    {
        // Back to zero for the next exchange (syncPointList sums whatever the fields hold)
        for (const label p : needed)
        {
            pointNeeded_[p] = false;
            pointU_[p] = Zero;
            pointW_[p] = Zero;
        }
        for (const label c : cellsTouched_) cellSlot_[c] = -1;
        cellsTouched_.clear();
        cellW_.clear();
    }
}
