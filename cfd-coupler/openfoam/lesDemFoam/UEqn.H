// Momentum predictor. fvOptions supply S_U (meanVelocityForce in the periodic pipe); the
// particles' source S_p = particleSource - particleK U (demCoupling::sources).
tmp<fvVectorMatrix> tUEqn
(
    fvm::ddt(U) + fvm::div(phi, U)
  + turbulence->divDevReff(U)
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
    solve(UEqn == -fvc::grad(p));
    fvOptions.correct(U);
}
