//! Integration tests of `fdi-vocab`: the names agree with the serialised fields, the order is
//! the paper's, and the checks refuse what cannot be classified.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use fdi_vocab::{Coefficient, Coefficients, Evidence, VocabError};

fn sample() -> Coefficients {
    Coefficients {
        a_dis_chg: 1.0,
        b_dis_chg: 2.0,
        c_dis_chg: 3.0,
        n_cc: 4.0,
        c_disrow_peak: 5.0,
        f_chg: 6.0,
        c_disrow_peak_row: None,
        n_cc_healthy: None,
        f_chg_median: None,
    }
}

#[test]
fn every_key_is_the_serialised_field_of_its_value() {
    let c = sample();
    let serialised = serde_json::to_value(&c).unwrap();
    let fields = serialised.as_object().unwrap();
    assert_eq!(fields.len(), 6);
    for (k, v) in c.named() {
        assert_eq!(fields[k.key()].as_f64(), Some(v), "{k}");
        assert_eq!(c.to_json()[k.key()].as_f64(), Some(v), "{k}");
    }
    // The paper's order (Tables 2-4) and symbols.
    let symbols: Vec<String> = Coefficient::ALL.iter().map(|c| c.to_string()).collect();
    assert_eq!(
        symbols,
        [
            "A_dis_chg",
            "B_dis_chg",
            "C_dis_chg",
            "n_cc",
            "C_disrow_peak",
            "f_chg"
        ]
    );
    assert_eq!(c.named().map(|(_, v)| v), [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
}

#[test]
fn checks_refuse_what_cannot_be_classified() {
    assert!(sample().check().is_ok());
    for k in Coefficient::ALL {
        let mut text = serde_json::to_value(sample()).unwrap();
        text[k.key()] = serde_json::json!(-1.0);
        let c: Coefficients = serde_json::from_value(text).unwrap();
        match c.check() {
            Err(VocabError::Coefficient { name, value }) => {
                assert_eq!((name, value), (k.key(), -1.0));
            }
            other => panic!("{k}: {other:?}"),
        }
    }
    let mut c = sample();
    c.n_cc_healthy = Some(0.0);
    assert!(matches!(c.check(), Err(VocabError::ZeroHealthyNcc)));
    c.n_cc_healthy = Some(f64::INFINITY);
    assert!(matches!(
        c.check(),
        Err(VocabError::Coefficient {
            name: "n_cc_healthy",
            ..
        })
    ));
    let mut e = Evidence::inputs(2);
    assert!(e.check().is_ok());
    e.input_gains = vec![1.0, f64::NAN];
    assert!(matches!(e.check(), Err(VocabError::Evidence { .. })));
    e.input_gains = vec![1.0, 1.0];
    e.misfit_chg = Some(-0.5);
    assert!(matches!(e.check(), Err(VocabError::NegativeMisfit)));
    assert!(matches!(
        Evidence::inputs(0).check(),
        Err(VocabError::NoInputs)
    ));
    let e = Coefficients::from_json_str("{\"a_dis_chg\": 1}").unwrap_err();
    assert!(e.to_string().starts_with("invalid coefficients: "), "{e}");
}

#[test]
fn indices_are_one_based_in_files() {
    let mut c = sample();
    c.c_disrow_peak_row = Some(0);
    let text = serde_json::to_string(&c).unwrap();
    assert!(text.contains("\"c_disrow_peak_row\":1"), "{text}");
    assert_eq!(
        Coefficients::from_json_str(&text)
            .unwrap()
            .c_disrow_peak_row,
        Some(0)
    );
    let zero = text.replace("\"c_disrow_peak_row\":1", "\"c_disrow_peak_row\":0");
    assert!(Coefficients::from_json_str(&zero).is_err());
}

#[test]
fn deviations_single_out_the_channels_beyond_a_limit() {
    let mut e = Evidence::inputs(2);
    assert_eq!(e.largest_deviation(), None);
    e.output_deviations = vec![0.5, -12.0, 10.0, 3.0];
    e.input_deviations = vec![-2.0, 11.0];
    assert_eq!(e.largest_deviation(), Some(12.0));
    // Beyond means strictly beyond, in either direction.
    assert_eq!(e.deviating_outputs(10.0), [1]);
    assert_eq!(e.deviating_inputs(10.0), [1]);
    assert_eq!(e.deviating_outputs(2.0), [1, 2, 3]);
    assert_eq!(e.deviating_inputs(1.0), [0, 1]);
    assert!(e.deviating_inputs(20.0).is_empty());
    e.misfit_chg = Some(0.0);
    assert!(e.check().is_ok());
    // An output's zero counts as its gain does: output 1 by its offset, output 2 by both
    // (output 3, at exactly 10, is not beyond).
    e.output_offsets = vec![-15.0, 11.0, 0.0, 0.0];
    assert_eq!(e.largest_deviation(), Some(15.0));
    assert_eq!(e.deviating_outputs(10.0), [0, 1]);
    assert!(e.offset_dominates(0) && !e.offset_dominates(1) && !e.offset_dominates(3));
    // At exactly the limit an offset, like an input gain, is not beyond it; and where an
    // output's gain and zero deviate equally, the gain is named.
    e.output_offsets[2] = 10.0;
    assert_eq!(e.deviating_outputs(10.0), [0, 1]);
    assert_eq!(e.deviating_inputs(11.0), Vec::<usize>::new());
    e.output_offsets[1] = -12.0;
    assert!(!e.offset_dominates(1));
    e.output_offsets[3] = f64::NAN;
    assert!(e.check().is_err());
}
