//! The browser's local storage: text under a key, JSON values, and the entries the app restores at
//! start (an entry that no longer parses is removed). Outside a browser nothing is stored.

use serde::Serialize;
use serde::de::DeserializeOwned;

fn storage() -> Option<web_sys::Storage> {
    web_sys::window().and_then(|w| w.local_storage().ok().flatten())
}

/// Saves text under `key`; `false` when the storage is full or disabled (only the convenience is
/// lost).
pub fn store(key: &str, value: &str) -> bool {
    storage().is_some_and(|s| s.set_item(key, value).is_ok())
}

/// The text stored under `key`, if any.
pub fn load(key: &str) -> Option<String> {
    storage().and_then(|s| s.get_item(key).ok().flatten())
}

/// Removes the entry under `key`.
pub fn forget(key: &str) {
    if let Some(s) = storage() {
        let _ = s.remove_item(key);
    }
}

/// Saves `value` as JSON under `key`; `false` when it could not be stored (see [`store`]).
pub fn store_json<T: Serialize>(key: &str, value: &T) -> bool {
    serde_json::to_string(value).is_ok_and(|text| store(key, &text))
}

/// The JSON value stored under `key`, if there is one that parses.
pub fn load_json<T: DeserializeOwned>(key: &str) -> Option<T> {
    load(key).and_then(|text| serde_json::from_str(&text).ok())
}

/// The stored entry under `key` as read by `parse`; an entry that no longer parses is removed.
pub fn restore<T>(key: &str, parse: impl FnOnce(&str) -> Option<T>) -> Option<T> {
    let text = load(key)?;
    let value = parse(&text);
    if value.is_none() {
        forget(key);
    }
    value
}

/// Stores `value` as JSON under `key`, or removes the entry for `None`; `false` if it could not be
/// stored (full or disabled storage: it then holds until the reload only, and no older entry
/// comes back instead).
pub fn persist<T: Serialize>(key: &str, value: Option<&T>) -> bool {
    let stored = value.is_some_and(|v| store_json(key, v));
    if !stored {
        forget(key);
    }
    stored || value.is_none()
}
