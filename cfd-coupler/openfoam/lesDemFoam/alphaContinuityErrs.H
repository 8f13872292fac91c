// Continuity errors of ddt(alpha) + div(alpha phi) = 0 (pimpleFoam's report when alpha = 1).
{
    volScalarField contErr(fvc::div(alphaPhi) + fvc::ddt(alpha));

    scalar sumLocalContErr = runTime.deltaTValue()*mag(contErr)().weightedAverage(mesh.V()).value();
    scalar globalContErr = runTime.deltaTValue()*contErr.weightedAverage(mesh.V()).value();
    cumulativeContErr += globalContErr;

    Info<< "time step continuity errors : sum local = " << sumLocalContErr
        << ", global = " << globalContErr
        << ", cumulative = " << cumulativeContErr
        << endl;
}
