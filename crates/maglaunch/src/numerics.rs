//! Elementary functions for the right-hand sides' hot paths.
//!
//! `exp` is libm's most frequent call in a run (four per cart RHS for the levitation law, two
//! per UAV RHS for the stall blend): through the PLT and glibc's errno wrapper it costs about
//! 55 instructions a call; this one, inlined, about 25 (measured with callgrind, see
//! `benches/README.md`). `exp_lanes` does the same arithmetic for several arguments at once
//! as whole-array steps, which the compiler pairs in SIMD registers: the four supports' laws
//! in one cart RHS cost 105 instructions less than four calls of `exp`, with the same bits.
//!
//! ```text
//!   x = k ln2/N + r,  N = 128,  k = round(x N/ln2),  |r| <= ln2/(2N) ~ 0.0027
//!   exp(x) = 2^(k div N) * 2^((k mod N)/N) * exp(r)
//!   2^(j/N) = T_j (1 + t_j)    (T_j the nearest double, t_j its relative remainder)
//!   exp(r) - 1 = r + r^2/2 + r^3/6 + r^4/24 + r^5/120   (truncation < 2^-60 relative)
//! ```
//!
//! `ln2/N` is split into a head with 20 trailing zero bits, so that `k ln2_hi` is exact for
//! every `|k| < 2^17`, and a tail. The table is generated in 60-digit decimal arithmetic by
//! `tools/gen_exp_table.py`. The result is within 1 ulp of the exact value; the test compares
//! it with `f64::exp` (glibc's, correctly rounded in all but rare cases) over a million
//! arguments. Outside `|x| <= 700` (overflow, subnormal results, infinities, NaN) it defers to
//! `f64::exp`.
//!
//! `atan2`, `asin` and `hypot` skip the libm call where an argument is an exact zero: a run
//! without lateral motion keeps roll, yaw, sideslip and the lateral velocity exactly zero,
//! and there libm's results are known exactly (IEEE 754 and C99 Annex F.10: `atan2(±0, x)
//! = ±0` for `x > 0`, `asin(±0) = ±0`, `hypot(x, ±0) = |x|`), so the results are the same
//! bits. Such a call costs about 90 instructions through glibc's wrapper; the test, two.

const N: i64 = 128;
const INV_LN2_N: f64 = 184.6649652337873;
const LN2_N_HI: f64 = 0.0054152123475432745;
const LN2_N_LO: f64 = 5.812982117197185e-13;
/// `1.5 * 2^52`: adding it rounds a number below `2^51` in magnitude to an integer, which then
/// sits in the low bits of the sum's representation.
const ROUND_SHIFT: f64 = 6755399441055744.0;

/// `e^x`, within 1 ulp (see the module header).
#[inline]
#[allow(clippy::neg_cmp_op_on_partial_ord)] // one comparison sends NaN and |x| > 700 to libm
pub fn exp(x: f64) -> f64 {
    if !(x.abs() <= 700.0) {
        return x.exp();
    }
    let shifted = shift(x);
    reconstruct(reduce(x, shifted), shifted)
}

/// `y.atan2(x)`, without the call for an exact zero `y` and a positive `x` (the result is `y`).
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    if y == 0.0 && x > 0.0 {
        y
    } else {
        y.atan2(x)
    }
}

/// `x.asin()`, without the call for an exact zero (the result is `x`).
#[inline]
pub fn asin(x: f64) -> f64 {
    if x == 0.0 {
        x
    } else {
        x.asin()
    }
}

/// `x.hypot(y)`, without the call for an exact zero `y` (the result is `|x|`).
#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    if y == 0.0 {
        x.abs()
    } else {
        x.hypot(y)
    }
}

/// `e^x` of each of `L` arguments: [`exp`]'s arithmetic lane by lane, the same results to the
/// bit, written as whole-array steps so that the compiler can pair the lanes in SIMD
/// registers (the levitation law's four supports). Any argument outside `|x| <= 700` sends
/// all of them through [`exp`].
#[inline(always)]
pub fn exp_lanes<const L: usize>(x: [f64; L]) -> [f64; L] {
    // `all(<= 700)` is false for a NaN too: one comparison a lane.
    if !x.iter().all(|v| v.abs() <= 700.0) {
        return x.map(exp);
    }
    // Plain loops over the lanes: written with `array::map` and `from_fn`, the library's
    // build spent about 110 instructions a call more in iterator code (callgrind).
    let mut shifted = [0.0; L];
    for (s, v) in shifted.iter_mut().zip(&x) {
        *s = shift(*v);
    }
    let mut r = [0.0; L];
    for ((r, v), s) in r.iter_mut().zip(&x).zip(&shifted) {
        *r = reduce(*v, *s);
    }
    let mut out = [0.0; L];
    for ((o, r), s) in out.iter_mut().zip(&r).zip(&shifted) {
        *o = reconstruct(*r, *s);
    }
    out
}

/// `x N/ln2 + 1.5 * 2^52`: `k = round(x N/ln2)` in the low bits of its representation.
#[inline(always)]
fn shift(x: f64) -> f64 {
    x * INV_LN2_N + ROUND_SHIFT
}

/// `r = x - k ln2/N` (in two parts, exact to the tail's rounding).
#[inline(always)]
fn reduce(x: f64, shifted: f64) -> f64 {
    let kd = shifted - ROUND_SHIFT;
    (x - kd * LN2_N_HI) - kd * LN2_N_LO
}

/// `2^(k div N) T_j (1 + t_j + (exp(r) - 1))` from `r` and the shifted `k`.
#[inline(always)]
fn reconstruct(r: f64, shifted: f64) -> f64 {
    let k = (shifted.to_bits() as i64) - (ROUND_SHIFT.to_bits() as i64);
    let (t, tail) = EXP2_TABLE[(k & (N - 1)) as usize];
    // 2^(k div N) T_j: the exponent added to T_j's bits (a normal number for |x| <= 700).
    let scale = f64::from_bits(t.to_bits().wrapping_add(((k >> 7) as u64) << 52));
    let r2 = r * r;
    let poly = tail + r + r2 * (0.5 + r * (1.0 / 6.0)) + r2 * r2 * (1.0 / 24.0 + r * (1.0 / 120.0));
    scale + scale * poly
}

/// `(T_j, t_j)`: `2^(j/128) = T_j (1 + t_j)`, from `tools/gen_exp_table.py`.
#[rustfmt::skip]
#[allow(clippy::approx_constant)] // generated: entry 64 is sqrt(2), as it must be
const EXP2_TABLE: [(f64, f64); N as usize] = [
    (1.0, 0.0),
    (1.0054299011128027, 9.447885451727066e-17),
    (1.0108892860517005, -1.507066976926039e-17),
    (1.016378314910953, -5.679155082825012e-17),
    (1.0218971486541166, 4.9997448722726326e-17),
    (1.0274459491187637, -4.823683599994895e-17),
    (1.0330248790212284, 7.357846871247418e-18),
    (1.0386341019613787, 5.773230223741951e-17),
    (1.0442737824274138, 8.189317638195515e-17),
    (1.0499440858006872, 5.326891139980878e-17),
    (1.0556451783605572, 1.6665881442326747e-18),
    (1.061377227289262, -1.128113245461828e-17),
    (1.0671404006768237, -7.402825309426177e-17),
    (1.0729348675259756, -3.578659767309563e-18),
    (1.0787607977571199, -6.170654745608695e-17),
    (1.0846183622133092, 2.919139999949279e-17),
    (1.0905077326652577, -2.7939114859515733e-17),
    (1.0964290818163769, -5.399285355184285e-17),
    (1.102382583307841, 4.776959425256223e-17),
    (1.1083684117236787, -7.927701432338473e-17),
    (1.1143867425958924, 9.341710609905046e-17),
    (1.1204377524096067, -5.534520675707472e-17),
    (1.1265216186082418, 4.585670326662351e-17),
    (1.1326385195987192, 2.8582430411116143e-17),
    (1.1387886347566916, 7.826573258636076e-17),
    (1.1449721444318042, 4.053626906769216e-17),
    (1.1511892299529827, 2.823784425951061e-17),
    (1.1574400736337511, -7.882802262487991e-17),
    (1.1637248587775775, 3.2904726646008416e-17),
    (1.1700437696832502, -1.5792094703347882e-18),
    (1.1763969916502812, 4.721368121170128e-17),
    (1.182784710984341, 1.3045277096919659e-17),
    (1.189207115002721, 3.3484623336251524e-17),
    (1.1956643920398273, 3.8611199774925664e-17),
    (1.202156731452703, 5.527550048505249e-17),
    (1.2086843236265816, -3.927184172445234e-17),
    (1.215247359980469, -6.346552106729483e-17),
    (1.2218460329727576, -8.684417614865944e-17),
    (1.22848053610687, -1.5456342819397733e-17),
    (1.2351510639369334, -8.70763476495455e-17),
    (1.241857812073484, 3.750854201303127e-17),
    (1.2486009771892048, -6.616854503526488e-17),
    (1.255380757024691, -5.346099009198751e-18),
    (1.2621973503942507, -2.443726321015018e-17),
    (1.2690509571917332, 2.1023049675215714e-18),
    (1.275941778396392, 7.771067937501065e-17),
    (1.2828700160787783, 1.3357510088834541e-17),
    (1.2898358734066657, 6.938291696959204e-17),
    (1.2968395546510096, 1.9572585293112036e-17),
    (1.3038812651919358, 6.632256961675804e-17),
    (1.3109612115247644, -5.478069123926778e-17),
    (1.318079601266064, -4.140839310392624e-17),
    (1.3252366431597413, -2.1571477251208752e-17),
    (1.3324325470831615, -3.8287766552120535e-17),
    (1.339667524053303, 6.663804589232195e-17),
    (1.3469417862329458, 2.3936187400285282e-17),
    (1.3542555469368927, 5.68648095791174e-17),
    (1.3616090206382248, 1.1264523354521684e-18),
    (1.3690024229745905, 7.007875046906994e-17),
    (1.3764359707545302, -5.0119214278381254e-17),
    (1.383909881963832, -4.8923067513522756e-17),
    (1.3914243757719262, -3.5260089953269434e-17),
    (1.3989796725383112, -6.872303720902018e-17),
    (1.4065759938190154, 5.001446664133532e-18),
    (1.4142135623730951, -6.835808657661922e-17),
    (1.4218926021691656, -1.1307344092910212e-17),
    (1.42961333839197, -8.416011634717156e-18),
    (1.4373759974489824, -2.9247977035436566e-17),
    (1.4451808069770467, -2.092304381843353e-17),
    (1.4530279958490526, -3.9778645875427124e-17),
    (1.460917794180647, -3.833464968654295e-17),
    (1.4688504333369818, 5.763611164480894e-17),
    (1.4768261459394993, -2.3591094770850053e-17),
    (1.4848451658727524, 7.260074661098575e-17),
    (1.4929077282912648, 9.50689710108796e-18),
    (1.5010140696264256, -4.272956133839906e-17),
    (1.5091644275934228, -6.735219232374683e-17),
    (1.5173590411982147, -2.8396044410430936e-17),
    (1.5255981507445384, -7.226635472101257e-17),
    (1.533881997840956, 5.786121003395918e-17),
    (1.5422108254079407, 5.1548301170786783e-17),
    (1.550584877685, -9.416257568878152e-18),
    (1.559004400237837, 2.4253985766689806e-17),
    (1.567469639965553, -6.604314051707707e-17),
    (1.5759808451078865, -6.432131775424189e-18),
    (1.5845382652524937, -1.2204007601863921e-17),
    (1.593142151342267, -6.336161863401293e-17),
    (1.6017927556826934, -3.7800879246373815e-17),
    (1.6104903319492543, 1.5341410053603723e-17),
    (1.6192351351948637, 1.2932855580427452e-17),
    (1.6280274218573478, -4.123367330661149e-17),
    (1.6368674497669644, 4.703083974463456e-17),
    (1.645755478153965, -6.152602891550265e-17),
    (1.6546917676561943, 5.827849326195279e-17),
    (1.6636765803267364, 3.540948262646183e-17),
    (1.6727101796415966, -3.2741571320938764e-17),
    (1.681792830507429, 4.875160526227062e-17),
    (1.6909247992693053, -5.718569790077838e-17),
    (1.7001063537185235, -4.719539664590972e-18),
    (1.709337763100463, -5.773451958805706e-17),
    (1.718619298122478, -1.0772487078934056e-17),
    (1.7279512309618377, -6.221808618533911e-17),
    (1.7373338352737062, 1.821405440362259e-17),
    (1.746767386199169, -6.155536546227639e-17),
    (1.7562521603732995, 1.685487290628973e-17),
    (1.7657884359332727, 5.3581249177694816e-17),
    (1.7753764925265212, 3.621615935336894e-17),
    (1.785016611318935, 8.588379527574144e-18),
    (1.7947090750031072, 1.01562190116415e-17),
    (1.804454167806624, -2.869134889187244e-17),
    (1.8142521755003989, -5.495118966122005e-17),
    (1.8241033854070534, -5.56965572431627e-17),
    (1.8340080864093424, 1.790126907604513e-17),
    (1.843966568958626, -3.2211766346200164e-17),
    (1.8539791250833855, 5.265370768556274e-17),
    (1.864046048397789, 3.5089866402403033e-17),
    (1.8741676341103, -3.266924100901318e-17),
    (1.8843441790323345, -4.3657593008079375e-17),
    (1.8945759815869656, 1.7963932659833022e-17),
    (1.9048633418176741, 3.4300925275214166e-17),
    (1.9152065613971474, -5.545065618639427e-17),
    (1.925605943636125, -5.149009745457733e-17),
    (1.9360617934922943, 5.336805878514151e-17),
    (1.9465744175792332, 3.498978661192973e-17),
    (1.9571441241754002, 4.5784915277060095e-17),
    (1.9677712232331759, -5.241934575393899e-17),
    (1.978456026387951, 2.0414278897578303e-17),
    (1.9891988469672663, 4.124842848606488e-18),
];

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place between two finite doubles of one sign.
    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    #[test]
    fn xval_exp_within_one_ulp_of_libm_over_a_million_arguments() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut worst = (0, 0.0);
        let mut differing = 0;
        for i in 0..1_000_000 {
            // Half over the whole range, half where the models use it (gaps over decay lengths).
            let x = if i % 2 == 0 { rng.random_range(-700.0..700.0) } else { rng.random_range(-20.0..1.0) };
            let d = ulps(exp(x), x.exp());
            differing += usize::from(d > 0);
            if d > worst.0 {
                worst = (d, x);
            }
        }
        assert!(worst.0 <= 1, "exp({}) is {} ulp from libm's", worst.1, worst.0);
        // They agree almost always (1,162 of 1e6 differ, measured): one table entry an ulp
        // off would make about 4,000 differ, a wrong polynomial term most of them.
        assert!(differing < 3_000, "{differing} of 1e6 results differ from libm's by 1 ulp");
    }

    #[test]
    fn analytic_exp_lanes_is_exp_to_the_bit() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for _ in 0..100_000 {
            let x: [f64; 4] = std::array::from_fn(|_| rng.random_range(-30.0..1.0));
            let lanes = exp_lanes(x);
            for (l, v) in lanes.iter().zip(x) {
                assert_eq!(l.to_bits(), exp(v).to_bits(), "exp_lanes at {v}");
            }
        }
        // One argument outside the table's range sends every lane to `exp`.
        let x = [-1.0, 710.0, f64::NAN, -800.0];
        let lanes = exp_lanes(x);
        assert_eq!((lanes[0], lanes[1], lanes[3]), (exp(-1.0), 710.0_f64.exp(), (-800.0_f64).exp()));
        assert!(lanes[2].is_nan());
    }

    /// The zero shortcuts give libm's bits, signed zeros included, and leave every other
    /// argument (tiny, negative `x`, NaN, infinities) to libm.
    #[test]
    fn analytic_zero_shortcuts_are_libms_results() {
        let args = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            1e-300,
            -1e-300,
            5e-324,
            0.5,
            -0.5,
            3.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
        for &y in &args {
            assert!(same(asin(y), y.asin()), "asin({y:e})");
            for &x in &args {
                assert!(same(atan2(y, x), y.atan2(x)), "atan2({y:e}, {x:e})");
                assert!(same(hypot(x, y), x.hypot(y)), "hypot({x:e}, {y:e})");
            }
        }
    }

    #[test]
    fn analytic_exp_exact_points_and_the_fallback() {
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(exp(-0.0), 1.0);
        // The table's ends, the reduction's ties and the models' arguments.
        let ln2_over_n = std::f64::consts::LN_2 / 128.0;
        for x in
            [700.0, -700.0, 1e-300, -1e-300, 0.5, -0.0066 / 0.0021, 127.5 * ln2_over_n, -0.5 * ln2_over_n]
        {
            assert!(ulps(exp(x), x.exp()) <= 1, "{x}");
        }
        assert_eq!(exp(710.0), 710.0_f64.exp());
        assert_eq!(exp(-746.0), 0.0);
        assert_eq!(exp(f64::INFINITY), f64::INFINITY);
        assert_eq!(exp(f64::NEG_INFINITY), 0.0);
        assert!(exp(f64::NAN).is_nan());
    }
}
