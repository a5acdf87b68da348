<?xml version="1.0" encoding="UTF-8"?>
<fmiReferences xmlns:fmi-ls="http://fmi-standard.org/fmi-ls-manifest"
    fmi-ls:fmi-ls-name="org.fmi-standard.fmi-ls-ref"
    fmi-ls:fmi-ls-version="1.0.0-alpha.1"
    fmi-ls:fmi-ls-description="Layered Standard providing information on related files included in an FMU.">
  <Related type="application/x-ssp-parameter-set" source="paper.ssv" role="parameter" description="The paper's parameters (the FMU's start values)"/>
  <Related type="application/x-ssp-parameter-set" source="mass-removed.ssv" role="parameter" description="The paper's parameters with the inertia dropped (massless = true, Fig. 14b)"/>
  <Related type="text/csv" source="../reference/default_experiment.csv" role="result" description="Reference result of the default experiment (paper set)"/>
</fmiReferences>
