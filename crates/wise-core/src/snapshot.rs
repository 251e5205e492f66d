//! Snapshots as versioned bytes: a magic, a format version, what kind of object took it and
//! the identity of its configuration, then the body (postcard). A snapshot of another
//! format, object or configuration is refused with a clear error, never misread.

use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::batch::BatchEngine;
use crate::error::{Result, WiseError};

/// First bytes of every snapshot.
pub const MAGIC: [u8; 8] = *b"WISESNAP";
/// The format version written; a snapshot of another version is refused.
pub const VERSION: u16 = 5;

fn damaged(message: impl Into<String>) -> WiseError {
    WiseError::argument("data", message)
}

/// 64-bit FNV-1a of `bytes` (Fowler, Noll & Vo): a stable fingerprint, not a secure hash.
pub fn fingerprint(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The identity of an engine's configuration: the craft, the surroundings, the hydro
/// method, the integration step, the weather and the variations its episodes are drawn from (what must
/// agree for a restored state to mean the same).
pub fn engine_identity(engine: &BatchEngine) -> u64 {
    let model = engine.model();
    let c = engine.config();
    let text = serde_json::to_string(&(
        &model.craft.config,
        &model.env,
        model.hydro,
        c.dt.to_bits(),
        c.substeps,
        engine.weather_config(),
        engine.randomize(),
    ))
    .expect("configurations serialise");
    fingerprint(text.as_bytes())
}

/// Encode `body`, taken by an object of kind `kind` with configuration `identity`.
pub fn encode<T: Serialize>(kind: &str, identity: u64, body: &T) -> Result<Vec<u8>> {
    let mut out = MAGIC.to_vec();
    out.extend_from_slice(&VERSION.to_le_bytes());
    postcard::to_extend(&(kind, identity, body), out).map_err(|e| damaged(format!("cannot encode the snapshot: {e}")))
}

/// Decode a snapshot taken by an object of kind `kind` with configuration `identity`.
pub fn decode<T: DeserializeOwned>(bytes: &[u8], kind: &str, identity: u64) -> Result<T> {
    let Some(rest) = bytes.strip_prefix(&MAGIC[..]) else {
        return Err(damaged("not a wise-gym snapshot (no WISESNAP header)"));
    };
    if rest.len() < 2 {
        return Err(damaged("the snapshot is truncated"));
    }
    let version = u16::from_le_bytes([rest[0], rest[1]]);
    if version != VERSION {
        return Err(damaged(format!(
            "snapshot format version {version}, this build reads version {VERSION}"
        )));
    }
    let ((k, id, body), extra): ((String, u64, T), &[u8]) =
        postcard::take_from_bytes(&rest[2..]).map_err(|e| damaged(format!("the snapshot is damaged ({e})")))?;
    if !extra.is_empty() {
        return Err(damaged(format!(
            "the snapshot is damaged ({} bytes after its end)",
            extra.len()
        )));
    }
    if k != kind {
        return Err(damaged(format!("a snapshot of a {k}, not of a {kind}")));
    }
    if id != identity {
        return Err(damaged(
            "the snapshot was taken with another configuration (craft, hydro method, step or task)",
        ));
    }
    Ok(body)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_refusals() {
        let bytes = encode("simulator", 7, &vec![1.5_f64, -0.0, f64::MIN_POSITIVE]).unwrap();
        let back: Vec<f64> = decode(&bytes, "simulator", 7).unwrap();
        assert_eq!(
            back.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            [1.5_f64, -0.0, f64::MIN_POSITIVE].map(f64::to_bits)
        );
        assert!(decode::<Vec<f64>>(&bytes, "task", 7)
            .unwrap_err()
            .to_string()
            .contains("not of a task"));
        assert!(decode::<Vec<f64>>(&bytes, "simulator", 8)
            .unwrap_err()
            .to_string()
            .contains("another configuration"));
        let mut old = bytes.clone();
        old[8] = 0;
        assert!(decode::<Vec<f64>>(&old, "simulator", 7)
            .unwrap_err()
            .to_string()
            .contains("version 0"));
        assert!(decode::<Vec<f64>>(b"garbage", "simulator", 7)
            .unwrap_err()
            .to_string()
            .contains("not a wise-gym snapshot"));
        assert!(decode::<Vec<f64>>(&bytes[..bytes.len() - 3], "simulator", 7).is_err());
        let mut longer = bytes.clone();
        longer.push(0);
        assert!(decode::<Vec<f64>>(&longer, "simulator", 7)
            .unwrap_err()
            .to_string()
            .contains("after its end"));
    }

    #[test]
    fn fingerprint_is_fnv1a() {
        // Published FNV-1a 64 test vectors (Fowler, Noll & Vo).
        assert_eq!(fingerprint(b""), 0xcbf29ce484222325);
        assert_eq!(fingerprint(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fingerprint(b"foobar"), 0x85944171f73967e8);
    }
}
