//! Where the design at start-up comes from: a shared link in the URL fragment, else the
//! autosaved working copy, else the default preset; and what to tell the user about it. A
//! corrupted working copy is kept aside under a rescue key before autosave can replace it.
//! An embedded page (`?embed=1`) never reads the working copy: it shows the shared design or
//! the default preset, the same for every visitor of the page that embeds it.

use linklab_kin::presets::{self, PRESETS};
use linklab_kin::share;

use crate::state::Store;
use crate::storage::{self, KeyValue};

/// The preset a first visit opens.
pub const DEFAULT_PRESET: &str = "puma560";
/// Prefix of the key a corrupted working copy is kept under: `linklab.v1.rescued.<ms>`.
pub const RESCUE_PREFIX: &str = "linklab.v1.rescued.";

/// The store to start with and the messages for the user.
pub struct Startup {
    pub store: Store,
    /// Good news or advice (a shared design was opened).
    pub notice: Option<String>,
    /// What went wrong and what was done instead.
    pub error: Option<String>,
}

fn default_store() -> Store {
    Store::new(presets::robot(DEFAULT_PRESET).unwrap_or_else(|| PRESETS[0].robot()))
        .expect("presets are valid (checked by tests)")
}

/// The shared design's code in URL `fragment` (without `#`): the value of its `d=` pair among
/// the `&`-joined ones (`d=…&embed=1`).
fn shared_code(fragment: &str) -> Option<&str> {
    fragment.split('&').find_map(|kv| kv.strip_prefix("d="))
}

/// The design shared in `fragment`, if it has one: the store, or why it could not be opened.
fn open_shared(fragment: &str) -> Option<Result<Store, String>> {
    let code = shared_code(fragment)?;
    Some(
        share::decode(code)
            .and_then(|s| {
                Store::with_joints(s.robot.clone(), s.q.unwrap_or_else(|| s.robot.q_home()))
            })
            .map_err(|e| {
                format!("The shared link could not be opened, so nothing was loaded from it:\n{e}")
            }),
    )
}

/// The start-up store of an embedded page: the design shared in `fragment`, else the default
/// preset (with the reason in `error` when the link is damaged).
pub fn embedded_store(fragment: &str) -> Startup {
    let (store, error) = match open_shared(fragment) {
        Some(Ok(store)) => (store, None),
        Some(Err(e)) => (default_store(), Some(e)),
        None => (default_store(), None),
    };
    Startup {
        store,
        notice: None,
        error,
    }
}

/// The start-up store for URL `fragment` (without `#`), reading and, for a rescue, writing `kv`;
/// `now_ms` names the rescue key.
pub fn initial_store(fragment: &str, kv: &mut dyn KeyValue, now_ms: f64) -> Startup {
    let error = match open_shared(fragment) {
        Some(Ok(store)) => {
            let notice = format!(
                "Opened a shared design, “{}”. It is not in your library: Save design to keep it.",
                store.robot().name
            );
            return Startup {
                store,
                notice: Some(notice),
                error: None,
            };
        }
        Some(Err(e)) => Some(e),
        None => None,
    };
    let (store, error) = match storage::load_working(kv) {
        Some(Ok(s)) => match Store::with_joints(s.robot, s.q) {
            Ok(store) => (store, error),
            Err(e) => (
                default_store(),
                Some(format!("The autosaved design is invalid ({e}); starting from the {DEFAULT_PRESET} preset.")),
            ),
        },
        Some(Err(e)) => {
            let raw = kv.get(storage::WORKING_KEY).unwrap_or_default();
            let rescue = format!("{RESCUE_PREFIX}{}", now_ms as u64);
            let where_ = if kv.set(&rescue, &raw).is_ok() {
                format!("it was kept as {rescue}")
            } else {
                "it could not be copied aside".to_string()
            };
            (
                default_store(),
                Some(format!("The autosaved design was corrupted ({e}); {where_}. Starting from the {DEFAULT_PRESET} preset.")),
            )
        }
        None => (default_store(), error),
    };
    Startup {
        store,
        notice: None,
        error,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::storage::memory::Mem;
    use crate::storage::{save_working, Stored};

    #[test]
    fn a_first_visit_opens_the_default_preset_quietly() {
        let s = initial_store("", &mut Mem::default(), 0.0);
        assert_eq!(s.store.robot(), &presets::robot(DEFAULT_PRESET).unwrap());
        assert_eq!((s.notice, s.error), (None, None));
    }

    #[test]
    fn a_shared_link_wins_over_the_working_copy_and_a_broken_one_says_so() {
        let mut kv = Mem::default();
        let ur5 = presets::robot("ur5").unwrap();
        let stored = Stored {
            q: ur5.q_home(),
            robot: ur5.clone(),
        };
        save_working(&mut kv, &stored, 1.0).unwrap();
        let stanford = presets::robot("stanford").unwrap();
        let link = format!("d={}", share::encode(&stanford, None));
        let s = initial_store(&link, &mut kv, 2.0);
        assert_eq!(s.store.robot(), &stanford);
        assert!(s.notice.unwrap().contains("shared design"));
        // A damaged link loads the working copy and explains.
        let s = initial_store("d=1.garbage", &mut kv, 3.0);
        assert_eq!(s.store.robot(), &ur5);
        assert!(s.error.unwrap().contains("could not be opened"));
    }

    #[test]
    fn an_embedded_page_opens_the_shared_design_or_the_default_never_the_working_copy() {
        let stanford = presets::robot("stanford").unwrap();
        let code = share::encode(&stanford, None);
        for fragment in [format!("d={code}&embed=1"), format!("embed=1&d={code}")] {
            let s = embedded_store(&fragment);
            assert_eq!(s.store.robot(), &stanford, "{fragment}");
            assert_eq!((s.notice, s.error), (None, None));
            // The app's own page reads the same link with the extra pair.
            assert_eq!(
                initial_store(&fragment, &mut Mem::default(), 0.0)
                    .store
                    .robot(),
                &stanford
            );
        }
        let s = embedded_store("embed=1");
        assert_eq!(s.store.robot(), &presets::robot(DEFAULT_PRESET).unwrap());
        assert_eq!((s.notice, s.error), (None, None));
        let s = embedded_store("d=1.garbage&embed=1");
        assert_eq!(s.store.robot(), &presets::robot(DEFAULT_PRESET).unwrap());
        assert!(s.error.unwrap().contains("could not be opened"));
    }

    #[test]
    fn a_corrupted_working_copy_is_kept_aside_and_the_default_opens() {
        let mut kv = Mem::default();
        kv.set(storage::WORKING_KEY, "{not json").unwrap();
        let s = initial_store("", &mut kv, 1234.0);
        let rescue = format!("{RESCUE_PREFIX}1234");
        assert_eq!(kv.get(&rescue).as_deref(), Some("{not json"));
        assert!(s.error.unwrap().contains(&rescue));
        assert_eq!(s.store.robot(), &presets::robot(DEFAULT_PRESET).unwrap());
        // With no room to keep it, it says so (and still opens).
        let mut full = Mem {
            quota: Some(0),
            ..Mem::default()
        };
        full.map
            .insert(storage::WORKING_KEY.into(), "{not json".into());
        let s = initial_store("", &mut full, 5.0);
        assert!(s.error.unwrap().contains("could not be copied aside"));
    }
}
