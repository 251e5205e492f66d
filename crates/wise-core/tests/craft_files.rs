//! Bad craft files fail with a clear error naming the field; none panics.

use wise_core::{Craft, CraftConfig, WiseError};

const WISE18: &str = include_str!("../craft/wise18.toml");

fn with_line_replaced(key: &str, value: &str) -> String {
    let mut done = false;
    WISE18
        .lines()
        .map(|l| {
            if !done && l.starts_with(&format!("{key} =")) {
                done = true;
                format!("{key} = {value}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn the_preset_is_valid() {
    CraftConfig::from_toml_str(WISE18, "wise18").expect("valid");
}

#[test]
fn missing_field_is_named() {
    let text: String = WISE18
        .lines()
        .filter(|l| !l.starts_with("iyy_kg_m2"))
        .collect::<Vec<_>>()
        .join("\n");
    let e = CraftConfig::from_toml_str(&text, "broken.toml").unwrap_err();
    assert!(matches!(e, WiseError::Parse { .. }));
    let m = e.to_string();
    assert!(m.contains("iyy_kg_m2") && m.contains("broken.toml"), "{m}");
}

#[test]
fn negative_mass_is_rejected_with_its_range() {
    let e = CraftConfig::from_toml_str(&with_line_replaced("mass_kg", "-7200.0"), "neg.toml").unwrap_err();
    let m = e.to_string();
    assert!(
        m.contains("mass.mass_kg") && m.contains("-7200") && m.contains("(0, 1000000]"),
        "{m}"
    );
}

#[test]
fn nan_is_rejected() {
    let e = CraftConfig::from_toml_str(&with_line_replaced("beam_m", "nan"), "nan.toml").unwrap_err();
    assert!(e.to_string().contains("hull.beam_m"), "{e}");
}

#[test]
fn unknown_field_is_rejected() {
    let text = WISE18.replace("[mass]\n", "[mass]\nmas_kg = 1.0\n");
    let e = CraftConfig::from_toml_str(&text, "typo.toml").unwrap_err();
    assert!(e.to_string().contains("mas_kg"), "{e}");
}

#[test]
fn ragged_aero_table_is_rejected() {
    let dir = std::env::temp_dir().join(format!("wise-core-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let toml = format!("{WISE18}\n[aero]\nmodel = \"table\"\ntable_file = \"t.csv\"\n");
    std::fs::write(dir.join("craft.toml"), toml).unwrap();
    std::fs::write(
        dir.join("t.csv"),
        "alpha_deg,h_over_c,elevator_deg,cl,cd,cm\n0,0.1,0,0.1,0.01,0\n0,0.1,5,0.1,0.01,0\n0,1,0,0.1,0.01,0\n\
         0,1,5,0.1,0.01,0\n5,0.1,0,0.5,0.02,0\n5,0.1,5,0.5,0.02,0\n5,1,0,0.5,0.02,0\n",
    )
    .unwrap();
    let e = Craft::load(dir.join("craft.toml").to_str().unwrap()).unwrap_err();
    assert!(e.to_string().contains("ragged grid"), "{e}");
    std::fs::write(dir.join("t.csv"), "alpha,h,e\n").unwrap();
    assert!(Craft::load(dir.join("craft.toml").to_str().unwrap()).is_err());
    std::fs::remove_file(dir.join("t.csv")).unwrap();
    let e = Craft::load(dir.join("craft.toml").to_str().unwrap()).unwrap_err();
    assert!(matches!(e, WiseError::Io { .. }), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn unknown_preset_is_named() {
    let e = Craft::load("wise99").unwrap_err();
    let m = e.to_string();
    assert!(m.contains("wise99") && m.contains("wise18"), "{m}");
}
