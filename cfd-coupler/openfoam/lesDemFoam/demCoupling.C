/*---------------------------------------------------------------------------*\
    demCoupling: the CFD side of the jkrflow coupling (see demCoupling.H).
\*---------------------------------------------------------------------------*/

#include "demCoupling.H"
#include "emptyPolyPatch.H"
#include "syncTools.H"
#include "fvcCurl.H"

#include "jkrflow/coupler/intercomm.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace cpl = jkrflow::coupler;

namespace
{

// Zhao & Shan's divided sphere: the centre and, on two shells, the 6 axis points and the 8
// points at polar angles pi/4, 3pi/4 and azimuths pi/4 .. 7pi/4, each carrying V_p/29.
const int nSub = 29;

std::vector<Foam::vector> subPointOffsets()
{
    std::vector<Foam::vector> d;
    d.push_back(Foam::vector::zero);
    const double shells[2] = {0.623926, 0.917902};
    const double h = std::sqrt(0.5);
    for (double s : shells)
    {
        for (int a = 0; a < 3; a++)
        {
            for (double sign : {-1.0, 1.0})
            {
                Foam::vector e(Foam::vector::zero);
                e[a] = sign*s;
                d.push_back(e);
            }
        }
        for (double z : {h, -h})
        {
            for (int k = 0; k < 4; k++)
            {
                const double phi = M_PI/4 + k*M_PI/2;
                d.push_back(s*Foam::vector(h*std::cos(phi), h*std::sin(phi), z));
            }
        }
    }
    return d;
}

const std::vector<Foam::vector> offsets = subPointOffsets();

} // namespace


std::string Foam::jkrflowFirstError(const std::string& mine)
{
    int n = int(mine.size()), nprocs = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
    std::vector<int> sizes(nprocs), displs(nprocs, 0);
    MPI_Allgather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, MPI_COMM_WORLD);
    for (int p = 1; p < nprocs; p++) displs[p] = displs[p - 1] + sizes[p - 1];
    std::string all(std::size_t(displs[nprocs - 1] + sizes[nprocs - 1]), ' ');
    MPI_Allgatherv(mine.data(), n, MPI_CHAR, &all[0], sizes.data(), displs.data(), MPI_CHAR, MPI_COMM_WORLD);
    for (int p = 0; p < nprocs; p++)
    {
        if (sizes[p] > 0) return all.substr(std::size_t(displs[p]), std::size_t(sizes[p]));
    }
    return std::string();
}


std::string Foam::jkrflowNumber(double x)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return buf;
}


Foam::demCoupling::demCoupling
(
    const fvMesh& mesh,
    const dimensionedScalar& nu,
    jkrflow::coupler::CfdSession& session,
    const jkrflow::coupler::Setup& setup,
    std::string error
)
:
    mesh_(mesh),
    session_(session),
    setup_(setup),
    search_(mesh),
    planes_(mesh),
    alpha_
    (
        IOobject("alphaDem", mesh.time().timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
        mesh,
        dimensionedScalar("one", dimless, 1.0),
        zeroGradientFvPatchScalarField::typeName
    ),
    fParticles_
    (
        IOobject("fParticles", mesh.time().timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
        mesh,
        dimensionedVector("zero", dimensionSet(1, -2, -2, 0, 0), Foam::vector::zero)
    ),
    kParticles_
    (
        IOobject("kParticles", mesh.time().timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
        mesh,
        dimensionedScalar("zero", dimensionSet(1, -3, -1, 0, 0), 0.0)
    ),
    implicit_(true),
    continuityCorrection_(true),
    centred_(false),
    alphaMin_(0.05),
    localSampling_(true)
{
    IOdictionary props
    (
        IOobject("demCouplingProperties", mesh.time().constant(), mesh, IOobject::READ_IF_PRESENT, IOobject::NO_WRITE)
    );
    // A misspelt entry would otherwise leave its default in force without a word.
    const wordList known
    {
        "FoamFile", "momentumCoupling", "alphaMin", "continuityCorrection", "volumeFraction", "sampling", "smoothing"
    };
    for (const word& key : props.toc())
    {
        if (!known.found(key))
        {
            std::string expected;
            for (label k = 1; k < known.size(); k++) expected += (k > 1 ? ", " : "") + known[k];
            FatalIOErrorInFunction(props) << "unknown entry " << key << " (expected " << expected.c_str() << ")"
                << exit(FatalIOError);
        }
    }
    const word coupling = props.lookupOrDefault<word>("momentumCoupling", "implicit");
    if (coupling != "implicit" && coupling != "explicit")
    {
        FatalIOErrorInFunction(props) << "momentumCoupling " << coupling
            << " is not one of: explicit implicit" << exit(FatalIOError);
    }
    implicit_ = coupling == "implicit";
    alphaMin_ = props.lookupOrDefault<scalar>("alphaMin", 0.05);
    if (!(alphaMin_ > 0 && alphaMin_ < 1))
    {
        FatalIOErrorInFunction(props) << "alphaMin " << alphaMin_ << " must be in (0, 1)" << exit(FatalIOError);
    }
    continuityCorrection_ = props.lookupOrDefault<Switch>("continuityCorrection", true);
    const word volumeFraction = props.lookupOrDefault<word>("volumeFraction", "divided");
    if (volumeFraction != "divided" && volumeFraction != "centred")
    {
        FatalIOErrorInFunction(props) << "volumeFraction " << volumeFraction
            << " is not one of: divided centred" << exit(FatalIOError);
    }
    centred_ = volumeFraction == "centred";
    smoothing_.reset(new particleSmoothing(mesh, props));
    const word sampling = props.lookupOrDefault<word>("sampling", "local");
    if (sampling != "local" && sampling != "full")
    {
        FatalIOErrorInFunction(props) << "sampling " << sampling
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
    Info<< "demCouplingProperties: momentumCoupling " << coupling << "; volumeFraction " << volumeFraction
        << "; alphaMin " << alphaMin_ << "; smoothing { width " << smoothing_->width() << "; steps "
        << smoothing_->steps() << "; tolerance " << smoothing_->tolerance() << "; }"
        << (smoothing_->active() ? "" : " (width 0: off)")
        << "; continuityCorrection " << Switch(continuityCorrection_) << "; sampling "
        << (localSampling_ ? "local" : "full") << nl << endl;

    // The case must be the DEM side's: its viscosity, and a mesh that fills the DEM box along the
    // periodic directions (the cyclic patches are the box's periodic faces).
    const double nuDem = setup_.mu_f/setup_.rho_f;
    if (error.empty() && std::abs(nu.value() - nuDem) > 1e-6*nuDem)
    {
        error = "the kinematic viscosity nu = " + std::to_string(nu.value())
            + " of constant/transportProperties differs from mu/rho = " + std::to_string(nuDem)
            + " of fix fluid/force";
    }
    const boundBox global(mesh.points(), true);
    for (int d = 0; d < 3 && error.empty(); d++)
    {
        const double L = setup_.hi[d] - setup_.lo[d];
        if (setup_.periodic[d]
         && (std::abs(global.min()[d] - setup_.lo[d]) > 1e-9*L || std::abs(global.max()[d] - setup_.hi[d]) > 1e-9*L))
        {
            error = std::string("the mesh spans ") + std::to_string(global.min()[d]) + " .. "
                + std::to_string(global.max()[d]) + " along the periodic direction " + char('x' + d)
                + ", the LAMMPS box " + std::to_string(setup_.lo[d]) + " .. " + std::to_string(setup_.hi[d]);
        }
    }
    const boundBox local(mesh.points(), false);
    cpl::Box mine;
    for (int d = 0; d < 3; d++)
    {
        mine.lo[d] = local.min()[d];
        mine.hi[d] = local.max()[d];
    }
    session_.send_domain(error, setup_.rho_f, setup_.mu_f, mine);
    if (!error.empty())
    {
        FatalErrorInFunction << "jkrflow coupling refused: " << error.c_str() << exit(FatalError);
    }
    Info<< "jkrflow coupling: CFD step " << setup_.steps_per_exchange*setup_.dt_dem << " s = "
        << setup_.steps_per_exchange << " DEM steps, " << (setup_.two_way ? "two-way" : "one-way")
        << (setup_.lagged ? ", lagged (the particles get the field before each step and move on while it steps)" : "")
        << (setup_.vorticity ? "" : "; no lift or torque on the DEM side: the vorticity is not sampled")
        << nl << endl;
}


Foam::scalar Foam::demCoupling::particleVolume() const
{
    return gSum((1.0 - alpha_.primitiveField())*mesh_.V().field());
}


void Foam::demCoupling::addPressureImpulse(const volScalarField& alpha, const volScalarField& p)
{
    const volVectorField gradp(fvc::grad(p));
    pressureImpulse_ += setup_.rho_f*mesh_.time().deltaTValue()
        *gSum((1.0 - alpha.primitiveField())*gradp.primitiveField()*mesh_.V().field());
}


Foam::vector Foam::demCoupling::sourceAt
(
    const volVectorField& U,
    const volVectorField& S,
    const volScalarField& K
) const
{
    return setup_.rho_f*gSum((S.primitiveField() - K.primitiveField()*U.primitiveField())*mesh_.V().field());
}


void Foam::demCoupling::log(std::int64_t step, const volVectorField& U, const std::vector<double>& extra) const
{
    const scalarField& V = mesh_.V().field();
    const Foam::vector P = setup_.rho_f*gSum(U.primitiveField()*V);
    const Foam::vector Pa = setup_.rho_f*gSum(alpha_.primitiveField()*U.primitiveField()*V);
    const scalar Ea = 0.5*setup_.rho_f*gSum(alpha_.primitiveField()*magSqr(U.primitiveField())*V);
    const scalar vp = particleVolume();
    if (!Pstream::master()) return;
    const fileName path = mesh_.time().rootPath()/mesh_.time().globalCaseName()/"jkrflow.dat";
    if (FILE* f = std::fopen(path.c_str(), "a"))
    {
        const Foam::vector& I = pressureImpulse_;
        std::fprintf(f, "%lld %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g",
                     (long long) step, mesh_.time().value(), vp, P[0], P[1], P[2], Pa[0], Pa[1], Pa[2],
                     I[0], I[1], I[2], Ea);
        for (const double x : extra) std::fprintf(f, " %.17g", x);
        std::fprintf(f, "\n");
        std::fclose(f);
    }
}


jkrflow::coupler::Command Foam::demCoupling::next(std::int64_t& step)
{
    return session_.next(step);
}


void Foam::demCoupling::writeTimings(double tSolve) const
{
    double t[5] = {session_.timings().wait - max(waitFirst_, 0.0), tLocate_, tAlpha_, tSolve, tSample_}, tmax[5];
    MPI_Reduce(t, tmax, 5, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
    if (!Pstream::master()) return;
    const fileName path = mesh_.time().rootPath()/mesh_.time().globalCaseName()/"jkrflow_timing.dat";
    if (FILE* f = std::fopen(path.c_str(), "w"))
    {
        std::fprintf(f, "# exchanges wait_dem locate alpha_source solve sample  (s, max over %d CFD ranks, "
                     "after the first exchange)\n%ld", Pstream::nProcs(), session_.timings().exchanges - 1);
        for (double v : tmax) std::fprintf(f, " %.6g", v);
        std::fprintf(f, "\n");
        std::fclose(f);
    }
}


Foam::label Foam::demCoupling::seedCell(long id) const
{
    if (id >= 0 && id < long(lastCellById_.size())) return lastCellById_[id];
    const auto it = lastCell_.find(id);
    return it != lastCell_.end() ? it->second : -1;
}


void Foam::demCoupling::rememberCell(long id, label c)
{
    if (id >= 0 && id < denseIds)
    {
        if (id >= long(lastCellById_.size())) lastCellById_.resize(std::size_t(id) + 1, -1);
        lastCellById_[id] = c;
    }
    else
    {
        lastCell_[id] = c;
    }
}


void Foam::demCoupling::receive()
{
    records_ = session_.receive_particles();
    double t0 = MPI_Wtime();
    const int W = cpl::particle_width;
    const label n = label(records_.size()/W);
    cells_.setSize(n);

    scalarField Vp(mesh_.nCells(), 0.0), Kp(mesh_.nCells(), 0.0);
    vectorField Fp(mesh_.nCells(), Foam::vector::zero);
    std::vector<int> found(n, 0);
    std::vector<std::pair<Foam::vector, scalar>> near;
    label larger = 0;   // particles whose volume exceeds their centre cell's
    const scalarField& Vcell = mesh_.V().field();

    // Points are located after a tiny shift in a fixed, irrational direction: a point exactly on
    // a face (a sphere centred on a processor boundary, say) then has one cell on one rank, not
    // one on each side, and no sub-volume is counted twice.
    const Foam::vector tieBreak(0.5377218, 0.2183311, 0.8142876);
    auto wrap = [this](point p)
    {
        for (int d = 0; d < 3; d++)
        {
            if (!setup_.periodic[d]) continue;
            const double L = setup_.hi[d] - setup_.lo[d];
            p[d] -= L*std::floor((p[d] - setup_.lo[d])/L);
        }
        return p;
    };

    // Walk across face planes from a seed cell, then search the octree: a walk stops at cyclic
    // and processor boundaries (the point is another rank's, or a wrapped image). `clearance`:
    // p's distance to the nearest face plane of its cell (negative: unknown).
    auto locate = [this](const point& p, label seed, scalar& clearance)
    {
        clearance = -1;
        label c = seed >= 0 ? planes_.walk(p, seed, clearance) : -1;
        if (c < 0)
        {
            c = search_.findCell(p, -1);
            if (c >= 0 && planes_.walk(p, c, clearance) != c) clearance = -1;
        }
        return c;
    };

    for (label k = 0; k < n; k++)
    {
        const double* r = &records_[std::size_t(k)*W];
        const long id = long(r[cpl::p_id]);
        const point x0 = wrap(point(r[cpl::p_x], r[cpl::p_y], r[cpl::p_z]));
        const label seed = seedCell(id);
        const double rad = r[cpl::p_radius];
        scalar clearance;
        const label c0 = locate(wrap(x0 + 1e-9*rad*tieBreak), seed < mesh_.nCells() ? seed : -1, clearance);
        cells_[k] = c0;
        if (c0 >= 0) rememberCell(id, c0);

        const double vSub = 4.0/3.0*M_PI*rad*rad*rad/nSub;
        if (c0 >= 0 && nSub*vSub > Vcell[c0]) larger++;
        // The force and the drag coefficient go with the sub-volumes, like the volume.
        const Foam::vector fSub = Foam::vector(r[cpl::p_fx], r[cpl::p_fy], r[cpl::p_fz])/nSub;
        const double kSub = r[cpl::p_k]/nSub;
        if (centred_ || (c0 >= 0 && clearance > rad*(1.0 + 4e-9)))   // (located: x0 + 1e-9 rad tieBreak)
        {
            // The whole sphere is in its centre's cell (the common case for cells larger than
            // the particles), or is put there (volumeFraction centred): no search for the sub-points.
            // Centred, a rank that does not hold the centre (a particle routed here for its
            // sub-points) adds nothing: the centre's rank adds it all.
            if (c0 >= 0)
            {
                Vp[c0] += nSub*vSub;
                Fp[c0] += nSub*fSub;
                Kp[c0] += r[cpl::p_k];
                found[k] = nSub;
            }
            continue;
        }
        // Only the face planes of c0 the sphere reaches can put a sub-point elsewhere: most
        // sub-points are placed by those (1 to 3) distances without a walk.
        if (c0 >= 0) planes_.reached(x0 + 1e-9*rad*tieBreak, c0, rad, near);
        for (const Foam::vector& off : offsets)
        {
            bool inC0 = c0 >= 0;
            for (std::size_t j = 0; j < near.size() && inC0 && mag(off) > 0; j++)
            {
                inC0 = near[j].second + rad*(near[j].first & off) <= 0;
            }
            scalar unused;
            const label c = inC0 ? c0 : locate(wrap(x0 + rad*(off + 1e-9*tieBreak)), c0, unused);
            if (c < 0) continue;
            Vp[c] += vSub;
            Fp[c] += fSub;
            Kp[c] += kSub;
            found[k]++;
        }
    }

    const double t1 = MPI_Wtime();
    tLocate_ += t1 - t0;   // the sub-points' search is most of it: counted as locating
    t0 = t1;

    // Sub-points outside the whole mesh (beyond a wall) go to the centre's cell. A rank that
    // holds only part of a particle's points reports its count, so the centre's rank knows how
    // many no rank holds; only such boundary particles are exchanged.
    std::vector<double> partial;
    for (label k = 0; k < n; k++)
    {
        if (found[k] > 0 && found[k] < nSub)
        {
            partial.push_back(records_[std::size_t(k)*W + cpl::p_id]);
            partial.push_back(found[k]);
        }
    }
    int nmine = int(partial.size()), nprocs = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
    std::vector<int> counts(nprocs), displs(nprocs, 0);
    MPI_Allgather(&nmine, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    for (int p = 1; p < nprocs; p++) displs[p] = displs[p - 1] + counts[p - 1];
    std::vector<double> all(displs[nprocs - 1] + counts[nprocs - 1] + 1);
    MPI_Allgatherv(partial.data(), nmine, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE,
                   MPI_COMM_WORLD);
    std::unordered_map<long, int> held;
    for (std::size_t m = 0; m + 1 < all.size(); m += 2) held[long(all[m])] += int(all[m + 1]);
    for (label k = 0; k < n; k++)
    {
        if (cells_[k] < 0 || found[k] == nSub) continue;
        const double* r = &records_[std::size_t(k)*W];
        const int missing = nSub - held[long(r[cpl::p_id])];
        const double rad = r[cpl::p_radius];
        Vp[cells_[k]] += missing*4.0/3.0*M_PI*rad*rad*rad/nSub;
        Fp[cells_[k]] += missing*Foam::vector(r[cpl::p_fx], r[cpl::p_fy], r[cpl::p_fz])/nSub;
        Kp[cells_[k]] += missing*r[cpl::p_k]/nSub;
    }

    const scalarField& V = mesh_.V().field();
    if (smoothing_->active())
    {
        // Per volume, spread by the filter (each integral kept), back to per cell
        Vp /= V;
        smoothing_->smooth(Vp, true);
        Vp *= V;
        if (setup_.two_way)   // one-way: the fluid takes no source, nothing else to spread
        {
            Kp /= V;
            smoothing_->smooth(Kp, true);
            Kp *= V;
            for (direction d = 0; d < 3; d++)
            {
                scalarField Fd(Fp.component(d)/V);
                smoothing_->smooth(Fd, false);
                Fp.replace(d, Fd*V);
            }
        }
    }
    scalarField& a = alpha_.primitiveFieldRef();
    label floored = 0;
    forAll(a, c)
    {
        a[c] = 1.0 - Vp[c]/V[c];
        if (a[c] < alphaMin_)
        {
            a[c] = alphaMin_;
            floored++;
        }
    }
    alpha_.correctBoundaryConditions();
    fParticles_.primitiveFieldRef() = Fp/V;
    fParticles_.correctBoundaryConditions();
    kParticles_.primitiveFieldRef() = Kp/V;
    kParticles_.correctBoundaryConditions();
    tAlpha_ += MPI_Wtime() - t0;
    reduce(floored, sumOp<label>());
    if (floored)
    {
        WarningInFunction << floored << " cells with alpha_f below " << alphaMin_ << " floored to it" << endl;
    }
    if (!warnedLarge_ && !smoothing_->active())
    {
        reduce(larger, sumOp<label>());
        if (larger)
        {
            warnedLarge_ = true;
            WarningInFunction << larger << " particles are larger than the cells that hold their centres: their"
                << " divided volume fills those cells, alpha_f there falls well below 1 and the drag law raises"
                << " their drag (a lone particle's, several times). Spread it with"
                << " smoothing { width W; } in constant/demCouplingProperties, W ~ 5 particle diameters"
                << " (cfd-coupler/openfoam/README.md, Smoothing). Warned once." << endl;
        }
    }
}


void Foam::demCoupling::sources
(
    const volVectorField& U,
    volVectorField& explicitPart,
    volScalarField& implicitCoeff
) const
{
    vectorField& S = explicitPart.primitiveFieldRef();
    scalarField& K = implicitCoeff.primitiveFieldRef();
    S = Foam::vector::zero;
    K = 0.0;
    if (setup_.two_way)
    {
        const scalar rho = setup_.rho_f;
        const scalar dt = setup_.steps_per_exchange*setup_.dt_dem;
        const vectorField& f = fParticles_.primitiveField();   // force on particles per volume
        const scalarField& k = kParticles_.primitiveField();   // their drag coefficients per volume
        // The fluid's drag relaxation rate K = sum(k)/(rho_f V): the physical one, bounded by the
        // drag law (no division by a slip that may vanish); the full rate at which particles held
        // in place take the fluid's momentum (free ones that follow the fluid within the step take
        // less, but a smaller K would make the exchange with held ones unstable).
        forAll(S, c)
        {
            const scalar Kc = k[c]/rho;
            if (implicit_)
            {
                // S - K U = -f/rho at the current U (U^n): the whole force, in its own direction;
                // K U^n+1 relaxes the change over the step implicitly
                K[c] = Kc;
                S[c] = Kc*U[c] - f[c]/rho;
            }
            else
            {
                S[c] = -f[c]/rho;
            }
        }
        // Explicit: U relaxes towards particles held in place at K/alpha_f per unit time (the
        // momentum equation is in alpha_f U), so with Euler in time a step of K dt/alpha_f above 1
        // overshoots and above 2 diverges (free particles that follow the fluid within the step
        // are gentler: this is the safe bound)
        const scalar worst = implicit_ ? 0 : gMax(k/alpha_.primitiveField())/rho*dt;
        if (worst > 1 && !warnedExplicit_)
        {
            warnedExplicit_ = true;
            WarningInFunction
                << "explicit momentum coupling: the CFD step times the particles' relaxation rate K/alpha_f"
                << " reaches " << worst << " (> 1) in a cell: the exchange oscillates and diverges near 2."
                << " Use momentumCoupling implicit (constant/demCouplingProperties) or a smaller CFD step"
                << " (fix cfd/couple every)." << endl;
        }
    }
    explicitPart.correctBoundaryConditions();
    implicitCoeff.correctBoundaryConditions();
}


void Foam::demCoupling::buildPointWeights() const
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
Foam::tmp<Foam::Field<Type>> Foam::demCoupling::pointValues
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
const Foam::vector& Foam::demCoupling::cellVorticity(Evaluator& vorticity, const label c) const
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
void Foam::demCoupling::localPointValues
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


void Foam::demCoupling::send(const volVectorField& U)
{
    const double t0 = MPI_Wtime();
    if (pointStart_.size() != mesh_.nPoints() + 1) buildPointWeights();
    const int W = cpl::particle_width, S = cpl::sample_width;
    // Each particle's tet (the cell centre and three vertices) and its weights
    const label n = cells_.size();
    std::vector<scalar> w4(std::size_t(4)*n, 0.0);
    std::vector<label> v3(std::size_t(3)*n, -1);
    forAll(cells_, k)
    {
        const label c = cells_[k];
        if (c < 0) continue;
        const double* r = &records_[std::size_t(k)*W];
        point x(r[cpl::p_x], r[cpl::p_y], r[cpl::p_z]);
        for (int d = 0; d < 3; d++)
        {
            if (!setup_.periodic[d]) continue;
            const double L = setup_.hi[d] - setup_.lo[d];
            x[d] -= L*std::floor((x[d] - setup_.lo[d])/L);
        }
        planes_.tetWeights(x, c, &w4[std::size_t(4)*k], &v3[std::size_t(3)*k]);
    }

    // The vorticity of each particle's cell, and the point values its tet reads (the vorticity
    // only when a force on the DEM side reads it: else it is sent as 0)
    const bool withVorticity = setup_.vorticity != 0;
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
        forAll(cells_, k)
        {
            if (withVorticity && cells_[k] >= 0) cellW[k] = cellVorticity(vorticity, cells_[k]);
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
            forAll(cells_, k)
            {
                if (cells_[k] >= 0) cellW[k] = vorticity[cells_[k]];
            }
        }
    }
    const vectorField& pU = localSampling_ ? pointU_ : tpU();
    const vectorField& pW = localSampling_ || !withVorticity ? pointW_ : tpW();   // (pointW_ is zero then)
    std::vector<double> out(std::size_t(n)*S, 0.0);
    forAll(cells_, k)
    {
        const label c = cells_[k];
        if (c < 0) continue;
        const scalar* w = &w4[std::size_t(4)*k];
        const label* v = &v3[std::size_t(3)*k];
        const Foam::vector u = w[0]*U[c] + w[1]*pU[v[0]] + w[2]*pU[v[1]] + w[3]*pU[v[2]];
        const Foam::vector om = w[0]*cellW[k] + w[1]*pW[v[0]] + w[2]*pW[v[1]] + w[3]*pW[v[2]];
        double* s = &out[std::size_t(k)*S];
        s[cpl::s_found] = 1.0;
        for (int d = 0; d < 3; d++)
        {
            s[cpl::s_ux + d] = u[d];
            s[cpl::s_wx + d] = om[d];
        }
        s[cpl::s_alpha] = alpha_[c];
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
    tSample_ += MPI_Wtime() - t0;
    session_.send_samples(out);
    if (waitFirst_ < 0)
    {
        // The first exchange builds the search tree and the addressing: timings start after it.
        waitFirst_ = session_.timings().wait;
        tLocate_ = tAlpha_ = tSample_ = 0;
    }
}
