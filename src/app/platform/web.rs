//! The browser: a file is bytes that arrive later (the file picker, a drop),
//! a save or an export is a download, the autosave lives in local storage,
//! and the address's fragment follows the student's place.

use super::Opened;
use crate::app::state::Store;
use eframe::egui;
use std::cell::RefCell;
use std::path::Path;
use std::rc::Rc;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// The platform is the browser.
pub const WEB: bool = true;

/// The local storage key of the autosave.
const AUTOSAVE_KEY: &str = "treestep.autosave";
/// The least time between two writes of the address: browsers refuse a page
/// that rewrites its history hundreds of times in a few seconds, and Play
/// moves many frames a second.
const ADDRESS_EVERY_S: f64 = 0.3;

/// The browser's side of the app.
pub struct Host {
    /// Files the browser has read, waiting for the next frame.
    arrived: Rc<RefCell<Vec<Opened>>>,
    ctx: Option<egui::Context>,
    /// The fragment last written to (or read from) the address.
    written: Option<String>,
    /// A fragment waiting for its turn to be written, and when it may be.
    pending: Option<String>,
    last_write: f64,
    /// The state last shown to scripts, so that only changes touch the page.
    shown: Vec<(String, String)>,
}

fn window() -> Option<web_sys::Window> {
    web_sys::window()
}

impl Host {
    pub fn new(ctx: Option<&egui::Context>) -> Host {
        // A new address (typed, or a link followed in this tab) wakes the
        // app, which reads it at its next frame.
        if let (Some(w), Some(c)) = (window(), ctx.cloned()) {
            let wake = Closure::<dyn Fn()>::new(move || c.request_repaint());
            let _ = w.add_event_listener_with_callback("hashchange", wake.as_ref().unchecked_ref());
            wake.forget();
        }
        Host {
            arrived: Default::default(),
            ctx: ctx.cloned(),
            written: None,
            pending: None,
            last_write: f64::NEG_INFINITY,
            shown: Vec::new(),
        }
    }

    /// Opens the browser's file picker; the file arrives at a later frame
    /// through [`Host::poll`].
    pub fn pick_lesson(&mut self) -> Result<Option<Opened>, String> {
        let fail = |_| "the browser would not open its file picker".to_string();
        let doc = window().and_then(|w| w.document()).ok_or("no page")?;
        let input: web_sys::HtmlInputElement = doc
            .create_element("input")
            .map_err(fail)?
            .dyn_into()
            .map_err(|_| "no file input".to_string())?;
        input.set_type("file");
        input.set_accept(".json,application/json");
        let (arrived, ctx) = (self.arrived.clone(), self.ctx.clone());
        let picked = input.clone();
        let on_change = Closure::once(move || {
            if let Some(file) = picked.files().and_then(|f| f.get(0)) {
                read_file(file, arrived, ctx);
            }
        });
        input.set_onchange(Some(on_change.as_ref().unchecked_ref()));
        on_change.forget();
        input.click();
        Ok(None)
    }

    /// The files the browser finished reading since the last frame.
    pub fn poll(&mut self) -> Option<Opened> {
        let mut a = self.arrived.borrow_mut();
        (!a.is_empty()).then(|| a.remove(0))
    }

    /// A file dropped on the page: read it, and open it when it arrives.
    pub fn dropped(&mut self, f: &egui::DroppedFileHandle) -> Option<Opened> {
        let (arrived, ctx, f) = (self.arrived.clone(), self.ctx.clone(), f.clone());
        wasm_bindgen_futures::spawn_local(async move {
            let name = f.path().display().to_string();
            if let Ok(bytes) = f.bytes_async().await {
                arrived.borrow_mut().push(Opened::Bytes(name, bytes));
                if let Some(c) = ctx {
                    c.request_repaint();
                }
            }
        });
        None
    }

    /// Saves by downloading: the browser puts the file where its downloads go.
    pub fn save_as(&mut self, suggested: &str, bytes: &[u8]) -> Result<Option<String>, String> {
        download(suggested, bytes, "application/json")?;
        Ok(Some(format!("{suggested} (downloaded)")))
    }

    /// An exported frame, as a download.
    pub fn deliver(&mut self, _dir: &Path, name: &str, bytes: &[u8]) -> Result<String, String> {
        let mime = if name.ends_with(".svg") {
            "image/svg+xml"
        } else {
            "image/png"
        };
        download(name, bytes, mime)?;
        Ok(format!("downloaded {name}"))
    }

    /// The address's fragment, when it is not the one this page last wrote:
    /// the student typed a new one or followed a link.
    pub fn address(&mut self) -> Option<String> {
        let hash = window()?.location().hash().ok()?;
        let f = hash.strip_prefix('#').unwrap_or(&hash).to_string();
        if self.written.as_deref() == Some(f.as_str()) || self.pending.as_deref() == Some(f.as_str()) {
            return None;
        }
        self.written = Some(f.clone());
        self.pending = None;
        Some(f)
    }

    /// Makes the address say `fragment`, without a new history entry, at
    /// most every [`ADDRESS_EVERY_S`]. Returns how long until a write that
    /// had to wait is due.
    pub fn set_address(&mut self, fragment: &str, now: f64) -> Option<f64> {
        if self.written.as_deref() != Some(fragment) {
            self.pending = Some(fragment.to_string());
        }
        let f = self.pending.clone()?;
        let wait = self.last_write + ADDRESS_EVERY_S - now;
        if wait > 0.0 {
            return Some(wait);
        }
        let w = window()?;
        let loc = w.location();
        let url = format!(
            "{}{}#{f}",
            loc.pathname().unwrap_or_default(),
            loc.search().unwrap_or_default()
        );
        if w.history()
            .and_then(|h| h.replace_state_with_url(&JsValue::NULL, "", Some(&url)))
            .is_ok()
        {
            self.written = Some(f);
            self.pending = None;
            self.last_write = now;
        }
        None
    }

    /// The page a shared link opens, without its fragment.
    pub fn page(&self) -> Option<String> {
        let href = window()?.location().href().ok()?;
        Some(href.split('#').next().unwrap_or_default().to_string())
    }

    /// Shows scripts and tests what is on the canvas, as `data-` attributes
    /// of the canvas element (the lesson, the frame, where the canvas is).
    pub fn show_state(&mut self, state: &[(&str, String)]) {
        let Some(canvas) = window()
            .and_then(|w| w.document())
            .and_then(|d| d.get_element_by_id(CANVAS_ID))
        else {
            return;
        };
        for (k, v) in state {
            let known = self.shown.iter_mut().find(|(n, _)| n == k);
            if known.as_ref().is_some_and(|(_, old)| old == v) {
                continue;
            }
            let _ = canvas.set_attribute(&format!("data-{k}"), v);
            match known {
                Some((_, old)) => *old = v.clone(),
                None => self.shown.push((k.to_string(), v.clone())),
            }
        }
    }

    /// Milliseconds since the page's navigation began.
    pub fn now_ms() -> f64 {
        window().and_then(|w| w.performance()).map_or(0.0, |p| p.now())
    }

    /// No frame log in the browser.
    pub fn frame_log() -> bool {
        false
    }

    /// The autosave: the browser's local storage for this site.
    pub fn autosave() -> Option<Box<dyn Store>> {
        window()?.local_storage().ok()??;
        Some(Box::new(LocalStore))
    }
}

fn read_file(file: web_sys::File, arrived: Rc<RefCell<Vec<Opened>>>, ctx: Option<egui::Context>) {
    wasm_bindgen_futures::spawn_local(async move {
        let name = file.name();
        let Ok(buf) = wasm_bindgen_futures::JsFuture::from(file.array_buffer()).await else {
            return;
        };
        let bytes = js_sys::Uint8Array::new(&buf).to_vec();
        arrived.borrow_mut().push(Opened::Bytes(name, bytes));
        if let Some(c) = ctx {
            c.request_repaint();
        }
    });
}

/// Hands `bytes` to the browser as a download called `name`.
fn download(name: &str, bytes: &[u8], mime: &str) -> Result<(), String> {
    let fail = |_| format!("{name}: the browser refused the download");
    let doc = window().and_then(|w| w.document()).ok_or("no page")?;
    let parts = js_sys::Array::of1(&js_sys::Uint8Array::from(bytes));
    let opts = web_sys::BlobPropertyBag::new();
    opts.set_type(mime);
    let blob = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &opts).map_err(fail)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(fail)?;
    let a: web_sys::HtmlAnchorElement = doc
        .create_element("a")
        .map_err(fail)?
        .dyn_into()
        .map_err(|_| format!("{name}: no link element"))?;
    a.set_href(&url);
    a.set_download(name);
    a.click();
    // The download has its own copy once it starts; free the URL after.
    let revoke = Closure::once(move || {
        let _ = web_sys::Url::revoke_object_url(&url);
    });
    if let Some(w) = window() {
        let _ = w.set_timeout_with_callback_and_timeout_and_arguments_0(revoke.as_ref().unchecked_ref(), 60_000);
    }
    revoke.forget();
    Ok(())
}

/// An autosave in local storage.
struct LocalStore;

impl Store for LocalStore {
    fn load(&self) -> Option<String> {
        window()?.local_storage().ok()??.get_item(AUTOSAVE_KEY).ok()?
    }

    fn store(&self, text: &str) -> Result<(), String> {
        let s = window()
            .and_then(|w| w.local_storage().ok().flatten())
            .ok_or("no local storage")?;
        // Full storage (a browser's quota is a few megabytes) keeps the
        // last autosave that fitted.
        s.set_item(AUTOSAVE_KEY, text)
            .map_err(|_| "the browser's storage is full: the autosave is the last one that fitted".to_string())
    }

    fn set_aside(&self, why: &str) -> Result<String, String> {
        let s = window()
            .and_then(|w| w.local_storage().ok().flatten())
            .ok_or("no local storage")?;
        let text = s.get_item(AUTOSAVE_KEY).ok().flatten().unwrap_or_default();
        let stamp: String = String::from(js_sys::Date::new_0().to_iso_string())
            .chars()
            .filter(|c| c.is_ascii_alphanumeric())
            .collect();
        let key = format!("{AUTOSAVE_KEY}.{why}-{stamp}");
        s.set_item(&key, &text)
            .map_err(|_| "the browser's storage is full, so it is still in the autosave".to_string())?;
        let _ = s.remove_item(AUTOSAVE_KEY);
        Ok(format!("this browser's storage for the site, under the key {key}"))
    }
}

/// The id of the page's canvas (web/index.html).
pub const CANVAS_ID: &str = "treestep";

/// Starts the sandbox on the page's canvas, at the place the address names.
pub fn start() {
    wasm_bindgen_futures::spawn_local(async {
        let doc = window().and_then(|w| w.document());
        let canvas = doc
            .as_ref()
            .and_then(|d| d.get_element_by_id(CANVAS_ID))
            .and_then(|c| c.dyn_into::<web_sys::HtmlCanvasElement>().ok());
        let Some(canvas) = canvas else {
            return say("treestep: the page has no canvas to draw on.");
        };
        let started = eframe::WebRunner::new()
            .start(
                canvas,
                eframe::WebOptions {
                    // Dithering is a shader pass over every pixel: on a
                    // software renderer (no GPU) it halves the frame rate.
                    dithering: false,
                    ..Default::default()
                },
                Box::new(|cc| Ok(Box::new(crate::app::TreestepApp::on_web(cc)))),
            )
            .await;
        match started {
            Ok(()) => {
                if let Some(l) = doc.and_then(|d| d.get_element_by_id("loading")) {
                    l.remove();
                }
            }
            Err(e) => say(&format!(
                "treestep could not start here: {}. It needs WebGL.",
                e.as_string().unwrap_or_else(|| format!("{e:?}"))
            )),
        }
    });
}

/// Replaces the page's loading note with `text`.
fn say(text: &str) {
    if let Some(l) = window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id("loading"))
    {
        l.set_text_content(Some(text));
    }
}
