//! Entry point trunk builds: mounts [`psc_app::App`] into the page body.

fn main() {
    console_error_panic_hook::set_once();
    leptos::mount::mount_to_body(psc_app::App);
}
