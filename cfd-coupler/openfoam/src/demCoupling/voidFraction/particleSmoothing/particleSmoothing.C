/*---------------------------------------------------------------------------*\
    particleSmoothing: implicit diffusion of the particles' cell fields (see particleSmoothing.H).
\*---------------------------------------------------------------------------*/

#include "particleSmoothing.H"
#include "gaussLaplacianScheme.H"
#include "zeroGradientFvPatchFields.H"

#include <cmath>


Foam::particleSmoothing::particleSmoothing(const fvMesh& mesh, const dictionary& props)
:
    mesh_(mesh),
    width_(0),
    steps_(3),
    tolerance_(1e-8)
{
    if (props.found("smoothing") && !props.isDict("smoothing"))
    {
        FatalIOErrorInFunction(props) << "smoothing must be a dictionary: smoothing { width W; } (m)"
            << exit(FatalIOError);
    }
    const dictionary dict(props.subOrEmptyDict("smoothing"));
    for (const word& key : dict.toc())
    {
        if (key != "width" && key != "steps" && key != "tolerance")
        {
            FatalIOErrorInFunction(dict) << "smoothing: unknown entry " << key
                << " (expected width, steps, tolerance)" << exit(FatalIOError);
        }
    }
    width_ = dict.lookupOrDefault<scalar>("width", 0);
    steps_ = dict.lookupOrDefault<label>("steps", 3);
    tolerance_ = dict.lookupOrDefault<scalar>("tolerance", 1e-8);
    if (!(width_ >= 0) || !std::isfinite(width_))
    {
        FatalIOErrorInFunction(props) << "smoothing width " << width_ << " must be >= 0 (m; 0: no smoothing)"
            << exit(FatalIOError);
    }
    if (steps_ < 1)
    {
        FatalIOErrorInFunction(props) << "smoothing steps " << steps_ << " must be >= 1" << exit(FatalIOError);
    }
    if (!(tolerance_ > 0 && tolerance_ < 1))
    {
        FatalIOErrorInFunction(props) << "smoothing tolerance " << tolerance_ << " must be in (0, 1)"
            << exit(FatalIOError);
    }
}


void Foam::particleSmoothing::smooth(scalarField& f, bool nonNegative) const
{
    if (!active()) return;
    const scalarField& V = mesh_.V().field();
    const scalar before = gSum(f*V);
    if (!psi_.valid())
    {
        psi_.reset
        (
            new volScalarField
            (
                IOobject("particleSmoothing", mesh_.time().timeName(), mesh_, IOobject::NO_READ, IOobject::NO_WRITE),
                mesh_,
                dimensionedScalar("zero", dimless, 0.0),
                zeroGradientFvPatchScalarField::typeName
            )
        );
        // tau = delta^2/(16 ln 2): the variance 2 tau per direction of a Gaussian of FWHM delta
        const scalar tau = sqr(width_)/(16*std::log(2.0));
        gamma_.reset
        (
            new surfaceScalarField
            (
                IOobject("particleSmoothingGamma", mesh_.time().timeName(), mesh_, IOobject::NO_READ, IOobject::NO_WRITE),
                mesh_,
                dimensionedScalar("gamma", dimArea, tau/steps_)
            )
        );
    }
    volScalarField& psi = psi_();
    psi.primitiveFieldRef() = f;
    psi.correctBoundaryConditions();

    IStringStream scheme("Gauss linear uncorrected");
    tmp<fv::laplacianScheme<scalar, scalar>> laplacian(fv::laplacianScheme<scalar, scalar>::New(mesh_, scheme));
    dictionary controls;
    controls.add("solver", "PCG");
    controls.add("preconditioner", "DIC");
    controls.add("tolerance", tolerance_);
    controls.add("relTol", 0.0);
    for (label s = 0; s < steps_; s++)
    {
        const volScalarField previous("particleSmoothingPrevious", psi);
        fvScalarMatrix eq
        (
            fvm::Sp(dimensionedScalar("one", dimless, 1.0), psi) - laplacian->fvmLaplacian(gamma_(), psi) == previous
        );
        const SolverPerformance<scalar> perf = eq.solve(controls);
        if (!perf.converged())
        {
            WarningInFunction << "smoothing: the diffusion solve did not reach tolerance " << tolerance_
                << " (residual " << perf.finalResidual() << " after " << perf.nIterations()
                << " iterations); the integral is still corrected" << endl;
        }
    }
    f = psi.primitiveField();
    // The integral to round-off whatever the solver's tolerance: a non-negative field (a volume, a
    // drag coefficient) is scaled, which keeps it non-negative; any other gets the defect spread
    // uniformly over the mesh's volume.
    if (nonNegative)
    {
        f = max(f, scalar(0));   // the solve's tolerance can leave -1e-8 far from the particles
        const scalar after = gSum(f*V);
        if (after > 0) f *= before/after;
    }
    else
    {
        f += (before - gSum(f*V))/gSum(V);
    }
}
