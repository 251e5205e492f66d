//! Built crafts, shared: a preset is built (hydrostatic tables and all) once per process.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

use wise_core::craft::presets;
use wise_core::{Craft, Result};

/// The craft `name_or_path`: presets from the cache, files built afresh (they may change).
pub fn load(name_or_path: &str) -> Result<Arc<Craft>> {
    if !presets::NAMES.contains(&name_or_path) {
        return Craft::load(name_or_path).map(Arc::new);
    }
    static CACHE: OnceLock<Mutex<HashMap<String, Arc<Craft>>>> = OnceLock::new();
    let cache = CACHE.get_or_init(|| Mutex::new(HashMap::new()));
    if let Some(c) = cache.lock().unwrap_or_else(|p| p.into_inner()).get(name_or_path) {
        return Ok(c.clone());
    }
    let craft = Arc::new(Craft::load(name_or_path)?);
    cache
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .insert(name_or_path.to_string(), craft.clone());
    Ok(craft)
}
