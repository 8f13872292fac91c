// Momentum predictor of the paper's eq. 2 (model A):
//   ddt(alpha U) + div(alpha phi U) - div(alpha nuEff (grad U + dev2 grad U^T))
//     = -alpha grad p + S_U + S_p
// alpha is the fluid volume fraction of two-way coupling and exactly 1 otherwise, which makes
// every product below exact: the standalone solver stays bit-identical to pimpleFoam. The viscous
// term is the turbulence model's divDevReff with alpha inside the divergence (conservative).
// fvOptions supply S_U (meanVelocityForce in the periodic pipe); the particles' source is
// S_p = S - K U, particles.SU(U) (momentumCoupling; zero standalone).
// In two-way coupling the continuity residual ddt(alpha) + div(alphaPhi) is taken off the operator,
// as DPMFoam does: alphaPhi is the last step's flux while alpha is new, so the residual is not zero
// where particles moved, and without this term a uniform U would not stay uniform. The operator is
// then alpha DU/Dt, which conserves momentum up to sum(U (ddt(alpha) + div(alphaPhi)) V) per step:
// U times the change of the particle volume since the flux was made (zero for a frozen bed).
// constant/demCouplingProperties continuityCorrection no leaves it out (bench/momentum_budget.py
// compares the two).
const volScalarField alphaNuEff("alphaNuEff", alpha*turbulence->nuEff());

tmp<fvVectorMatrix> tUEqn
(
    fvm::ddt(alpha, U) + fvm::div(alphaPhi, U)
  + (
      - fvc::div(alphaNuEff*dev2(T(fvc::grad(U))))
      - fvm::laplacian(alphaNuEff, U)
    )
 ==
    fvOptions(U)
  + particles.SU(U)
);
fvVectorMatrix& UEqn = tUEqn.ref();
if (continuityCorrection)
{
    UEqn -= fvm::Sp(fvc::ddt(alpha) + fvc::div(alphaPhi), U);
}

UEqn.relax();
fvOptions.constrain(UEqn);

if (pimple.momentumPredictor())
{
    solve(UEqn == -alpha*fvc::grad(p));
    fvOptions.correct(U);
}
