// One PIMPLE time step of the carrier flow (the standalone loop and the coupled loop alike).
while (pimple.loop())
{
    #include "UEqn.H"

    while (pimple.correct())
    {
        #include "pEqn.H"
    }

    if (pimple.turbCorr())
    {
        laminarTransport.correct();
        turbulence->correct();
    }
}
