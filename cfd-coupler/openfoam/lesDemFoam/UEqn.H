// Momentum predictor of the paper's eq. 2 (model A; DESIGN-physics.md §7):
//   ddt(alpha U) + div(alpha phi U) - div(alpha nuEff (grad U + dev2 grad U^T))
//     = -alpha grad p + S_U + S_p
// alpha is the fluid volume fraction of two-way coupling and exactly 1 otherwise, which makes
// every product below exact: the standalone solver stays bit-identical to pimpleFoam. The viscous
// term is the turbulence model's divDevReff with alpha inside the divergence (conservative, so the
// exchange conserves momentum). fvOptions supply S_U (meanVelocityForce in the periodic pipe);
// the particles' source S_p = particleSource - particleK U (demCoupling::sources).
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
  + particleSource
  - fvm::Sp(particleK, U)
);
fvVectorMatrix& UEqn = tUEqn.ref();

UEqn.relax();
fvOptions.constrain(UEqn);

if (pimple.momentumPredictor())
{
    solve(UEqn == -alpha*fvc::grad(p));
    fvOptions.correct(U);
}
