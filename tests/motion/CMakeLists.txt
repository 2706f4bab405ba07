# Motion commands and the demand pipeline tests.
