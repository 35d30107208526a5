"""``coupling_closure: fixed_mpm``, the paper's reading (docs/model.md §17.24): the clear-water
Meyer-Peter & Müller count, never changed. Nothing balances it; where its grains take more than
rho u*^2 the run is flagged over budget."""

FIXED_COUNT = True  # the coupling never changes the count


def balance_ratio(params, stage, sides, solution) -> float:
    return 1.0
