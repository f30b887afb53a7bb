//! Keeping designs in the browser: the autosaved working copy and a library of named designs,
//! over any key–value store (localStorage in the app, a map in tests).
//!
//! Keys are versioned (`linklab.v1.…`); every value is JSON holding a design file. An entry that
//! does not parse is listed as corrupted and is never overwritten or deleted by the app; a full
//! quota is reported and the working copy stays in memory.

use linklab_kin::codec::{robot_from_value, robot_to_value};
use linklab_kin::Robot;
use serde_json::{json, Value};

/// The working copy (autosaved on every change).
pub const WORKING_KEY: &str = "linklab.v1.working";
/// Prefix of the library entries: `linklab.v1.design.<id>`.
pub const DESIGN_PREFIX: &str = "linklab.v1.design.";
/// Schema of the stored values.
pub const SCHEMA: u64 = 1;

/// A string key–value store that may refuse writes.
pub trait KeyValue {
    fn get(&self, key: &str) -> Option<String>;
    /// Fails with the browser's words when the store is full or unavailable.
    fn set(&mut self, key: &str, value: &str) -> Result<(), String>;
    fn remove(&mut self, key: &str);
    fn keys(&self) -> Vec<String>;
}

/// A design with its joint values, as stored.
#[derive(Clone, Debug, PartialEq)]
pub struct Stored {
    pub robot: Robot,
    /// Joint values (rad or m), one per link.
    pub q: Vec<f64>,
}

/// One library entry as listed.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    pub id: String,
    /// The name it was saved as (or the key, for a corrupted entry).
    pub name: String,
    /// Last modified, ms since the Unix epoch (0 when unknown).
    pub modified_ms: f64,
    /// The design, or why it cannot be read.
    pub content: Result<Stored, String>,
}

fn encode(name: &str, modified_ms: f64, s: &Stored) -> String {
    json!({ "schema": SCHEMA, "name": name, "modified": modified_ms, "q": s.q, "design": robot_to_value(&s.robot) }).to_string()
}

/// Reads a stored value: (name, modified, content).
fn decode(text: &str) -> (Option<String>, f64, Result<Stored, String>) {
    let v: Value = match serde_json::from_str(text) {
        Ok(v) => v,
        Err(e) => return (None, 0.0, Err(format!("not valid JSON ({e})"))),
    };
    let name = v.get("name").and_then(Value::as_str).map(str::to_string);
    let modified = v.get("modified").and_then(Value::as_f64).unwrap_or(0.0);
    let content = (|| {
        match v.get("schema").and_then(Value::as_u64) {
            Some(SCHEMA) => {}
            Some(s) if s > SCHEMA => return Err(format!("saved by a newer LinkLab (schema {s})")),
            _ => return Err("not a LinkLab entry (no schema)".to_string()),
        }
        let robot = robot_from_value(v.get("design").ok_or("no design in the entry")?)
            .map_err(|e| e.to_string())?;
        let q: Vec<f64> = v
            .get("q")
            .and_then(Value::as_array)
            .map(|a| a.iter().filter_map(Value::as_f64).collect())
            .filter(|q: &Vec<f64>| q.len() == robot.links.len() && q.iter().all(|x| x.is_finite()))
            .unwrap_or_else(|| robot.q_home());
        Ok(Stored { robot, q })
    })();
    (name, modified, content)
}

/// Autosaves the working copy.
pub fn save_working(kv: &mut dyn KeyValue, s: &Stored, now_ms: f64) -> Result<(), String> {
    kv.set(WORKING_KEY, &encode(&s.robot.name, now_ms, s))
        .map_err(full_message)
}

/// The autosaved working copy: `None` when there is none, `Some(Err)` when it is corrupted
/// (it is then left in place, untouched, until the next successful autosave replaces it).
pub fn load_working(kv: &dyn KeyValue) -> Option<Result<Stored, String>> {
    kv.get(WORKING_KEY).map(|t| decode(&t).2)
}

/// Every library entry, newest first; corrupted ones included and marked.
pub fn list(kv: &dyn KeyValue) -> Vec<Entry> {
    let mut out: Vec<Entry> = kv
        .keys()
        .into_iter()
        .filter_map(|k| {
            k.strip_prefix(DESIGN_PREFIX)
                .map(|id| (id.to_string(), k.clone()))
        })
        .filter_map(|(id, key)| {
            let text = kv.get(&key)?;
            let (name, modified_ms, content) = decode(&text);
            Some(Entry {
                name: name.unwrap_or_else(|| key.clone()),
                id,
                modified_ms,
                content,
            })
        })
        .collect();
    out.sort_by(|a, b| {
        b.modified_ms
            .total_cmp(&a.modified_ms)
            .then_with(|| a.id.cmp(&b.id))
    });
    out
}

/// Saves a new library entry under a fresh id (never reusing a key, corrupted or not).
pub fn save_as(
    kv: &mut dyn KeyValue,
    name: &str,
    s: &Stored,
    now_ms: f64,
) -> Result<String, String> {
    let name = name.trim();
    if name.is_empty() {
        return Err("give the design a name".into());
    }
    let taken = kv.keys();
    let id = (0u64..)
        .map(|k| {
            format!(
                "{:x}{}",
                now_ms as u64,
                if k == 0 {
                    String::new()
                } else {
                    format!("-{k}")
                }
            )
        })
        .find(|id| {
            !taken
                .iter()
                .any(|t| t.strip_prefix(DESIGN_PREFIX) == Some(id))
        })
        .expect("an unused id exists");
    kv.set(&format!("{DESIGN_PREFIX}{id}"), &encode(name, now_ms, s))
        .map_err(full_message)?;
    Ok(id)
}

/// Overwrites a readable entry's design (keeping its name).
pub fn update(kv: &mut dyn KeyValue, id: &str, s: &Stored, now_ms: f64) -> Result<(), String> {
    let key = format!("{DESIGN_PREFIX}{id}");
    let (name, _, content) = decode(&kv.get(&key).ok_or("that design is no longer saved")?);
    content.map_err(|e| format!("that entry is corrupted and is left as it is: {e}"))?;
    kv.set(&key, &encode(name.as_deref().unwrap_or(id), now_ms, s))
        .map_err(full_message)
}

/// Renames a readable entry.
pub fn rename(kv: &mut dyn KeyValue, id: &str, new_name: &str, now_ms: f64) -> Result<(), String> {
    let new_name = new_name.trim();
    if new_name.is_empty() {
        return Err("a name cannot be empty".into());
    }
    let key = format!("{DESIGN_PREFIX}{id}");
    let (_, _, content) = decode(&kv.get(&key).ok_or("that design is no longer saved")?);
    let stored =
        content.map_err(|e| format!("that entry is corrupted and is left as it is: {e}"))?;
    kv.set(&key, &encode(new_name, now_ms, &stored))
        .map_err(full_message)
}

/// Deletes an entry; returns its raw value so the deletion can be undone with [`restore`].
pub fn delete(kv: &mut dyn KeyValue, id: &str) -> Option<String> {
    let key = format!("{DESIGN_PREFIX}{id}");
    let raw = kv.get(&key)?;
    kv.remove(&key);
    Some(raw)
}

/// Puts a deleted entry back exactly as it was.
pub fn restore(kv: &mut dyn KeyValue, id: &str, raw: &str) -> Result<(), String> {
    kv.set(&format!("{DESIGN_PREFIX}{id}"), raw)
        .map_err(full_message)
}

fn full_message(browser: String) -> String {
    format!(
        "Browser storage is full or unavailable ({browser}). Your design is kept in this tab; export it as JSON or delete saved designs to make room."
    )
}

/// An in-memory [`KeyValue`] with an optional quota, for the native tests.
#[cfg(test)]
pub(crate) mod memory {
    use super::KeyValue;
    use std::collections::BTreeMap;

    #[derive(Default)]
    pub(crate) struct Mem {
        pub map: BTreeMap<String, String>,
        /// Bytes (keys + values) the store holds before it refuses a write.
        pub quota: Option<usize>,
    }

    impl KeyValue for Mem {
        fn get(&self, key: &str) -> Option<String> {
            self.map.get(key).cloned()
        }
        fn set(&mut self, key: &str, value: &str) -> Result<(), String> {
            let used: usize = self
                .map
                .iter()
                .filter(|(k, _)| *k != key)
                .map(|(k, v)| k.len() + v.len())
                .sum();
            if self
                .quota
                .is_some_and(|q| used + key.len() + value.len() > q)
            {
                return Err("QuotaExceededError".into());
            }
            self.map.insert(key.into(), value.into());
            Ok(())
        }
        fn remove(&mut self, key: &str) {
            self.map.remove(key);
        }
        fn keys(&self) -> Vec<String> {
            self.map.keys().cloned().collect()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::memory::Mem;
    use super::*;
    use linklab_kin::presets;

    fn puma() -> Stored {
        let robot = presets::robot("puma560").unwrap();
        Stored {
            q: vec![0.1, 0.2, -0.3, 0.4, 0.5, 0.6],
            robot,
        }
    }

    #[test]
    fn working_copy_round_trips() {
        let mut kv = Mem::default();
        assert!(load_working(&kv).is_none());
        save_working(&mut kv, &puma(), 5.0).unwrap();
        assert_eq!(load_working(&kv).unwrap().unwrap(), puma());
    }

    #[test]
    fn library_save_rename_delete_restore() {
        let mut kv = Mem::default();
        let a = save_as(&mut kv, "first", &puma(), 1000.0).unwrap();
        let b = save_as(&mut kv, "second", &puma(), 1000.0).unwrap();
        assert_ne!(a, b, "same timestamp still gets a fresh id");
        let names: Vec<String> = list(&kv).iter().map(|e| e.name.clone()).collect();
        assert_eq!(names.len(), 2);
        rename(&mut kv, &a, "renamed", 2000.0).unwrap();
        assert_eq!(list(&kv)[0].name, "renamed", "newest first");
        let raw = delete(&mut kv, &a).unwrap();
        assert_eq!(list(&kv).len(), 1);
        restore(&mut kv, &a, &raw).unwrap();
        assert_eq!(list(&kv).len(), 2);
        assert!(save_as(&mut kv, "  ", &puma(), 3.0).is_err());
    }

    #[test]
    fn corrupted_and_foreign_entries_are_listed_and_never_touched() {
        let mut kv = Mem::default();
        let good = save_as(&mut kv, "good", &puma(), 10.0).unwrap();
        kv.map
            .insert(format!("{DESIGN_PREFIX}broken"), "{not json".into());
        kv.map.insert(
            format!("{DESIGN_PREFIX}future"),
            r#"{"schema":9,"name":"x"}"#.into(),
        );
        kv.map.insert("someone.else".into(), "hello".into());
        let entries = list(&kv);
        assert_eq!(entries.len(), 3);
        let broken = entries.iter().find(|e| e.id == "broken").unwrap();
        assert!(broken
            .content
            .as_ref()
            .unwrap_err()
            .contains("not valid JSON"));
        let future = entries.iter().find(|e| e.id == "future").unwrap();
        assert!(future
            .content
            .as_ref()
            .unwrap_err()
            .contains("newer LinkLab"));
        assert!(rename(&mut kv, "broken", "x", 1.0)
            .unwrap_err()
            .contains("corrupted"));
        assert!(update(&mut kv, "broken", &puma(), 1.0).is_err());
        assert_eq!(kv.map[&format!("{DESIGN_PREFIX}broken")], "{not json");
        assert_eq!(kv.map["someone.else"], "hello");
        assert!(entries
            .iter()
            .find(|e| e.id == good)
            .unwrap()
            .content
            .is_ok());
        kv.map.insert(WORKING_KEY.into(), "garbage".into());
        assert!(load_working(&kv).unwrap().is_err());
    }

    #[test]
    fn a_full_quota_is_a_clear_error_and_keeps_what_was_there() {
        let mut kv = Mem::default();
        save_working(&mut kv, &puma(), 1.0).unwrap();
        kv.quota = Some(kv.map.iter().map(|(k, v)| k.len() + v.len()).sum::<usize>() + 100);
        let before = kv.map.clone();
        let err = save_as(&mut kv, "big", &puma(), 2.0).unwrap_err();
        assert!(err.contains("storage is full"), "{err}");
        assert_eq!(kv.map, before);
    }
}
