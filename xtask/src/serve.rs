//! Serves dist/ for `cargo xtask serve`, the browser test and `bench app`, under a URL prefix (the
//! browser test mounts it at `/psc-ml-lab/` to prove that the build works under any base path).
//! tiny_http speaks HTTP; this file only maps paths under the mount to files, with wasm's MIME type.
//! Kept rather than `trunk serve` (0.21), which always builds and watches before it serves: it
//! cannot serve the dist/ that the `build` step or `serve --no-build` already has (the tests would
//! pay a second release build), and by default it adds its reload script and answers unknown paths
//! with index.html, so the browser test would no longer test the files that ship.

use anyhow::{Result, anyhow};
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use tiny_http::{Header, Method, Request, Response, Server};

/// Serves `dir` under the URL prefix `mount` (e.g. `/` or `/sub/app/`), one thread per request.
pub struct StaticServer {
    server: Server,
    dir: PathBuf,
    mount: String,
}

impl StaticServer {
    /// Binds to `addr`; port 0 picks a free port (see [`Self::addr`]).
    pub fn bind(addr: &str, dir: &Path, mount: &str) -> Result<Self> {
        let server = Server::http(addr).map_err(|e| anyhow!("binding {addr}: {e}"))?;
        let mount = format!("/{}/", mount.trim_matches('/')).replace("//", "/");
        Ok(Self {
            server,
            dir: dir.to_path_buf(),
            mount,
        })
    }

    pub fn addr(&self) -> SocketAddr {
        self.server
            .server_addr()
            .to_ip()
            .expect("bound to an IP address")
    }

    /// The URL of the mounted directory.
    pub fn url(&self) -> String {
        format!("http://{}{}", self.addr(), self.mount)
    }

    /// Serves until the process ends.
    pub fn serve_forever(self) {
        let site = Arc::new((self.dir, self.mount));
        for request in self.server.incoming_requests() {
            let site = Arc::clone(&site);
            std::thread::spawn(move || {
                // A client that hangs up early is not the server's problem.
                let _ = respond(request, &site.0, &site.1);
            });
        }
    }

    /// Serves on a background thread (for the browser test).
    pub fn spawn(self) -> String {
        let url = self.url();
        std::thread::spawn(move || self.serve_forever());
        url
    }
}

/// GET and HEAD (tiny_http leaves out HEAD's body) of the files under the mount.
fn respond(request: Request, dir: &Path, mount: &str) -> std::io::Result<()> {
    if !matches!(request.method(), Method::Get | Method::Head) {
        return request.respond(Response::empty(405));
    }
    let path = request.url().split(['?', '#']).next().unwrap_or("/");
    let response = match resolve(dir, mount, path) {
        Some(file) => match std::fs::read(&file) {
            Ok(body) => Response::from_data(body).with_header(header("Content-Type", mime(&file))),
            Err(_) => not_found(),
        },
        // `/sub/app` → `/sub/app/`, so relative asset paths resolve inside the mount.
        None if path == mount.trim_end_matches('/') => Response::from_data(Vec::new())
            .with_status_code(301)
            .with_header(header("Location", mount)),
        None => not_found(),
    };
    request.respond(response.with_header(header("Cache-Control", "no-cache")))
}

fn header(name: &str, value: &str) -> Header {
    Header::from_bytes(name, value).expect("ASCII header")
}

fn not_found() -> Response<std::io::Cursor<Vec<u8>>> {
    Response::from_string("not found")
        .with_status_code(404)
        .with_header(header("Content-Type", "text/plain"))
}

/// The file for a URL path, if it lies inside `dir` under `mount`; directories give index.html.
fn resolve(dir: &Path, mount: &str, path: &str) -> Option<PathBuf> {
    let rest = path.strip_prefix(mount)?;
    let mut file = dir.to_path_buf();
    for segment in rest.split('/').filter(|s| !s.is_empty()) {
        let segment = segment.replace("%20", " ");
        if segment == ".." || segment == "." || segment.contains('\\') {
            return None;
        }
        file.push(segment);
    }
    if file.is_dir() {
        file.push("index.html");
    }
    file.is_file().then_some(file)
}

fn mime(file: &Path) -> &'static str {
    match file.extension().and_then(|e| e.to_str()).unwrap_or("") {
        "html" => "text/html; charset=utf-8",
        "js" | "mjs" => "text/javascript; charset=utf-8",
        "wasm" => "application/wasm",
        "css" => "text/css; charset=utf-8",
        "svg" => "image/svg+xml",
        "png" => "image/png",
        "ico" => "image/x-icon",
        "json" | "webmanifest" => "application/json",
        "csv" | "txt" => "text/plain; charset=utf-8",
        _ => "application/octet-stream",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolve_stays_inside_the_mount() {
        let dir = std::env::temp_dir().join(format!("xtask-serve-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("a")).unwrap();
        std::fs::write(dir.join("index.html"), "x").unwrap();
        std::fs::write(dir.join("a/b.wasm"), "x").unwrap();
        assert_eq!(resolve(&dir, "/m/", "/m/"), Some(dir.join("index.html")));
        assert_eq!(
            resolve(&dir, "/m/", "/m/a/b.wasm"),
            Some(dir.join("a/b.wasm"))
        );
        assert_eq!(resolve(&dir, "/m/", "/a/b.wasm"), None, "outside the mount");
        assert_eq!(resolve(&dir, "/m/", "/m/../index.html"), None);
        assert_eq!(resolve(&dir, "/m/", "/m/missing.js"), None);
        assert_eq!(mime(Path::new("x_bg.wasm")), "application/wasm");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn serves_files_over_http() {
        use std::io::{Read, Write};
        let dir = std::env::temp_dir().join(format!("xtask-http-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("index.html"), "hello").unwrap();
        std::fs::write(dir.join("app_bg.wasm"), "\0asm").unwrap();
        let server = StaticServer::bind("127.0.0.1:0", &dir, "/sub/").unwrap();
        let addr = server.addr();
        server.spawn();
        let request = |method: &str, path: &str| {
            let mut s = std::net::TcpStream::connect(addr).unwrap();
            write!(
                s,
                "{method} {path} HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"
            )
            .unwrap();
            let mut text = String::new();
            s.read_to_string(&mut text).unwrap();
            text
        };
        let ok = request("GET", "/sub/?x=1");
        assert!(ok.starts_with("HTTP/1.1 200 OK"), "{ok}");
        assert!(
            ok.contains("Content-Type: text/html; charset=utf-8"),
            "{ok}"
        );
        assert!(ok.contains("Cache-Control: no-cache"), "{ok}");
        assert!(ok.ends_with("\r\n\r\nhello"), "{ok}");
        let wasm = request("GET", "/sub/app_bg.wasm");
        assert!(wasm.contains("Content-Type: application/wasm"), "{wasm}");
        let head = request("HEAD", "/sub/");
        assert!(
            head.starts_with("HTTP/1.1 200 OK") && head.ends_with("\r\n\r\n"),
            "{head}"
        );
        let moved = request("GET", "/sub");
        assert!(moved.starts_with("HTTP/1.1 301"), "{moved}");
        assert!(moved.contains("Location: /sub/"), "{moved}");
        assert!(request("GET", "/index.html").starts_with("HTTP/1.1 404"));
        assert!(request("POST", "/sub/").starts_with("HTTP/1.1 405"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
