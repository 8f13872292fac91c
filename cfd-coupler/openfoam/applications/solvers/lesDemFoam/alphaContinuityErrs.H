// Continuity errors of ddt(alpha) + div(alpha phi) = 0 (pimpleFoam's report when alpha = 1).
// With two-way coupling the particles' volume source is reported beside them on the final
// corrector, in the same measure (dt times the volume mean of |ddt(alpha)|): the pressure
// tolerance should leave a local error well below the source it enforces.
{
    const volScalarField ddtAlphaNow(fvc::ddt(alpha));
    volScalarField contErr(fvc::div(alphaPhi) + ddtAlphaNow);

    scalar sumLocalContErr = runTime.deltaTValue()*mag(contErr)().weightedAverage(mesh.V()).value();
    scalar globalContErr = runTime.deltaTValue()*contErr.weightedAverage(mesh.V()).value();
    cumulativeContErr += globalContErr;

    Info<< "time step continuity errors : sum local = " << sumLocalContErr
        << ", global = " << globalContErr
        << ", cumulative = " << cumulativeContErr
        << endl;

    if (alphaVaries && pimple.finalIter() && pimple.corrPISO() == pimple.nCorrPISO())
    {
        Info<< "particle volume source : sum local = "
            << runTime.deltaTValue()*mag(ddtAlphaNow)().weightedAverage(mesh.V()).value() << endl;
    }
}
