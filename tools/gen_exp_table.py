#!/usr/bin/env python3
"""Generates the table of crates/maglaunch/src/numerics.rs: 2^(i/128) for i = 0..127 as the
nearest double `hi` and the relative remainder `(2^(i/128) - hi) / hi` as a double, computed
in 60-digit decimal arithmetic. Prints Rust source lines; paste them into EXP2_TABLE."""
from decimal import Decimal, getcontext

getcontext().prec = 60
LN2 = Decimal(2).ln()
N = 128
for i in range(N):
    exact = (LN2 * i / N).exp()
    hi = float(exact)  # correctly rounded
    tail = float((exact - Decimal(hi)) / Decimal(hi))
    print(f"    ({hi!r}, {tail!r}),")
