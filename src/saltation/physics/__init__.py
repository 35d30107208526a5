"""Physics formulae of the model, one small tested function per equation of the paper."""
