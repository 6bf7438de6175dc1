//! Unit tests of the NumPy reader: headers, limits and dtypes.

use super::*;

/// A `.npy` of header `dict` padded to `length` bytes (with its newline), version
/// `version`, then `data`.
fn npy(version: u8, dict: &str, length: usize, data: &[u8]) -> Vec<u8> {
    let mut text = format!("{dict:length$}").into_bytes();
    text.truncate(length - 1);
    text.push(b'\n');
    let mut out = vec![0x93, b'N', b'U', b'M', b'P', b'Y', version, 0];
    match version {
        1 => out.extend((length as u16).to_le_bytes()),
        _ => out.extend((length as u32).to_le_bytes()),
    }
    out.extend(text);
    out.extend(data);
    out
}

/// The header of a `(rows, cols)` little-endian float64 array.
fn dict(shape: &str) -> String {
    format!("{{'descr': '<f8', 'fortran_order': False, 'shape': {shape}, }}")
}

fn floats(values: &[f64]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

fn read(bytes: &[u8]) -> Result<Array, ArrayProblem> {
    read_array(bytes, bytes.len() as u64, None)
}

/// The reason a stream is malformed (or what it gave instead, which no check expects).
fn reason(bytes: &[u8]) -> String {
    match read(bytes) {
        Err(ArrayProblem::Malformed { reason }) => reason,
        other => format!("not malformed: {other:?}"),
    }
}

#[test]
fn every_header_version_and_length_is_read() {
    let data = floats(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    // 118 bytes as NumPy pads it; 320 and exactly the limit need both length bytes.
    for (version, length) in [(1, 118), (1, 320), (2, 118), (3, 4000), (1, 10_000)] {
        let array = read(&npy(version, &dict("(3, 2)"), length, &data)).unwrap();
        assert_eq!(array.shape, [3, 2], "{version} {length}");
        assert_eq!(array.values, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(array.name, None);
    }
    // No values at all: the header ends the file.
    let empty = read(&npy(1, &dict("(0, 3)"), 118, &[])).unwrap();
    assert_eq!((empty.shape, empty.values), (vec![0, 3], vec![]));
}

#[test]
fn corrupt_headers_are_malformed_with_their_reason() {
    let data = floats(&[1.0, 2.0]);
    let good = npy(1, &dict("(2,)"), 118, &data);
    let mut magic = good.clone();
    magic[1] = b'X';
    assert!(reason(&magic).contains("signature"));
    let mut version = good.clone();
    version[6] = 4;
    assert!(reason(&version).contains("version 4.0"));
    version[6] = 1;
    version[7] = 1;
    assert!(reason(&version).contains("version 1.1"));
    // A length beyond the file (a corrupt 4-byte length), refused before it is read.
    let mut long = npy(2, &dict("(2,)"), 118, &data);
    long[8..12].copy_from_slice(&0xFFFF_FFF0u32.to_le_bytes());
    assert!(
        reason(&long).contains("4294967280 bytes"),
        "{}",
        reason(&long)
    );
    assert!(reason(&npy(1, &dict("(2,)"), 10_001, &data)).contains("limit of 10000"));
    assert!(reason(&good[..5]).contains("ends inside"));
    assert!(reason(&good[..9]).contains("ends inside"));
    assert!(reason(&good[..100]).contains("more than the file holds"));
    assert!(reason(&npy(1, "{'descr': '<f8'", 118, &data)).starts_with("bad header: "));
    assert!(!reason(&npy(1, "{'descr': '<f8'", 118, &data)).contains('\n'));
}

#[test]
fn deep_or_overflowing_shapes_are_refused_before_npyz_parses_them() {
    let data = floats(&[1.0]);
    for shape in ["(4294967296, 4294967296)", "[0, 4294967296, 4294967296]"] {
        let reason = reason(&npy(1, &dict(shape), 118, &data));
        assert!(reason.contains("2^64"), "{shape}: {reason}");
    }
    let quoted =
        "{\"descr\": '<f8', \"fortran_order\": False, \"shape\" : (4294967296, 4294967296)}";
    assert!(reason(&npy(1, quoted, 118, &data)).contains("2^64"));
    // 2^32 x 2^31 = 2^63 fits: refused for its size instead.
    let fits = read(&npy(1, &dict("(4294967296, 2147483648)"), 118, &data));
    assert!(
        matches!(fits, Err(ArrayProblem::TooLarge { .. })),
        "{fits:?}"
    );
    let deep = format!("{}1{}", "[".repeat(6), "]".repeat(6));
    assert!(reason(&npy(1, &dict(&deep), 128, &data)).contains("more than 6 deep"));
    // Six levels (with the dict's), and closing brackets, are not too deep.
    let nested = format!("{}2{}", "[".repeat(5), "]".repeat(5));
    let shallow = reason(&npy(
        1,
        &format!("{}{}", dict(&nested), "]]]]]]]"),
        128,
        &data,
    ));
    assert!(shallow.starts_with("bad header"), "{shallow}");
}

#[test]
fn brackets_count_by_depth_not_in_all() {
    // Eight brackets, three deep: a structured dtype, refused as such.
    let fields = "[('a', '<f8'), ('b', '<f8'), ('c', '<f8'), ('d', '<f8'), ('e', '<f8')]";
    let dict = format!("{{'descr': {fields}, 'fortran_order': False, 'shape': (2,), }}");
    let p = read(&npy(1, &dict, 128, &[0; 80]));
    assert!(matches!(p, Err(ArrayProblem::NotNumeric { .. })), "{p:?}");
}

#[test]
fn a_stream_shorter_than_its_size_says_how_many_values_it_held() {
    let bytes = npy(1, &dict("(4,)"), 118, &floats(&[1.0, 2.0, 3.0]));
    let error = read_array(&bytes[..], bytes.len() as u64 + 8, Some("y")).unwrap_err();
    assert_eq!(
        error,
        malformed("the file ends after 3 of the 4 values its header declares")
    );
}

#[test]
fn fortran_order_is_rearranged_in_c_order() {
    // Fortran storage of a 2 x 3 x 4 array: element (i, j, k) at i + 2 j + 6 k.
    let fortran: Vec<f64> = (0..24).map(f64::from).collect();
    let c: Vec<f64> = (0..2)
        .flat_map(|i| (0..3).flat_map(move |j| (0..4).map(move |k| f64::from(i + 2 * j + 6 * k))))
        .collect();
    assert_eq!(c_order(&[2, 3, 4], &fortran), c);
    assert_eq!(c_order(&[3], &[1.0, 2.0, 3.0]), [1.0, 2.0, 3.0]);
    assert_eq!(c_order(&[], &[7.0]), [7.0]);
}

#[test]
fn dtypes_not_read_are_named_as_numpy_names_them() {
    let kind = |s: &str| numeric(&DType::Plain(s.parse().unwrap())).unwrap_err();
    assert_eq!(kind("<c32"), "complex256");
    assert_eq!(kind("<f16"), "float128");
    assert_eq!(kind("|b1"), "bool");
    assert_eq!(kind("<U7"), "<U7");
}

#[test]
fn an_interrupted_read_is_retried_and_a_short_stream_filled_as_far_as_it_goes() {
    /// Interrupted once, then the bytes of `data`.
    struct Flaky {
        interrupted: bool,
        data: &'static [u8],
    }
    impl std::io::Read for Flaky {
        fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
            if !self.interrupted {
                self.interrupted = true;
                return Err(std::io::ErrorKind::Interrupted.into());
            }
            self.data.read(buf)
        }
    }
    let mut buf = [0u8; 4];
    let mut flaky = Flaky {
        interrupted: false,
        data: b"abcd",
    };
    assert_eq!(fill(&mut flaky, &mut buf).unwrap(), 4);
    assert_eq!(&buf, b"abcd");
    let mut short = Flaky {
        interrupted: true,
        data: b"ab",
    };
    assert_eq!(fill(&mut short, &mut buf).unwrap(), 2);
}
