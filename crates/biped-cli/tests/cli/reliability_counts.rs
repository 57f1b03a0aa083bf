//! Every count a user gives is bounded and zero is refused (issue: no panic, no allocation in
//! proportion to a typo): a clear error naming the flag and the range, a non-zero exit, fast.

use super::biped;
use biped_testkit::cli;

fn refused(args: &[&str], needle: &str) {
    cli::refused(&biped(args), &[needle]);
}

const HUGE: &str = "18446744073709551615";

#[test]
fn huge_and_zero_counts_are_refused_with_the_flag_and_its_range() {
    for (args, needle) in [
        (
            vec!["walk", "--subject", "average", "--steps", HUGE],
            "allowed 1 to 1000000",
        ),
        (
            vec!["walk", "--subject", "average", "--steps", "1000000000000"],
            "--steps 1000000000000",
        ),
        (
            vec![
                "walk",
                "--subject",
                "average",
                "--version",
                "3",
                "--steps",
                "0",
            ],
            "`--steps 0`",
        ),
        (
            vec!["walk", "--subject", "average", "--steps", "0"],
            "`--steps 0`",
        ),
        (
            vec!["animate", "--steps", HUGE, "--out", "/nonexistent/x.svg"],
            "allowed 1 to 1000",
        ),
        (
            vec!["animate", "--steps", "0", "--out", "/nonexistent/x.svg"],
            "`--steps 0`",
        ),
        (
            vec!["example", "three-link", "--steps", HUGE],
            "allowed 1 to 10000",
        ),
        (vec!["example", "three-link", "--steps", "0"], "`--steps 0`"),
        (
            vec!["variability", "calibrate", "--strides", HUGE],
            "allowed 2 to 1000000",
        ),
        (vec!["variability", "tune", "--sims", HUGE], "`--sims"),
        (vec!["variability", "tune", "--steps", "0"], "`--steps 0`"),
        (
            vec!["variability", "tune", "--threads", "10000"],
            "allowed 0 to 1024",
        ),
        (
            vec!["human-likeness", "--strides", HUGE],
            "allowed 1 to 5000",
        ),
    ] {
        refused(&args, needle);
    }
}
