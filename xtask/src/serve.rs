//! A tiny static file server for dist/ (std only): enough for the app and its browser test, with the
//! right MIME type for wasm. It can mount the directory under a prefix to prove that the build works
//! under any base path.

use anyhow::{Context, Result};
use std::io::{BufRead, BufReader, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::path::{Path, PathBuf};

/// Serves `dir` under the URL prefix `mount` (e.g. `/` or `/sub/app/`), one thread per connection.
pub struct StaticServer {
    listener: TcpListener,
    dir: PathBuf,
    mount: String,
}

impl StaticServer {
    /// Binds to `addr`; port 0 picks a free port (see [`Self::addr`]).
    pub fn bind(addr: &str, dir: &Path, mount: &str) -> Result<Self> {
        let listener = TcpListener::bind(addr).with_context(|| format!("binding {addr}"))?;
        let mount = format!("/{}/", mount.trim_matches('/')).replace("//", "/");
        Ok(Self {
            listener,
            dir: dir.to_path_buf(),
            mount,
        })
    }

    pub fn addr(&self) -> SocketAddr {
        self.listener.local_addr().expect("bound listener")
    }

    /// The URL of the mounted directory.
    pub fn url(&self) -> String {
        format!("http://{}{}", self.addr(), self.mount)
    }

    /// Serves until the process ends.
    pub fn serve_forever(self) {
        for stream in self.listener.incoming().flatten() {
            let dir = self.dir.clone();
            let mount = self.mount.clone();
            std::thread::spawn(move || {
                // A client that hangs up early is not the server's problem.
                let _ = handle(stream, &dir, &mount);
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

fn handle(mut stream: TcpStream, dir: &Path, mount: &str) -> std::io::Result<()> {
    let mut reader = BufReader::new(stream.try_clone()?);
    let mut request_line = String::new();
    reader.read_line(&mut request_line)?;
    // Skip the headers; nothing in them matters here.
    let mut header = String::new();
    while reader.read_line(&mut header)? > 2 {
        header.clear();
    }
    let mut parts = request_line.split_whitespace();
    let (method, target) = (parts.next().unwrap_or(""), parts.next().unwrap_or("/"));
    if method != "GET" && method != "HEAD" {
        return respond(
            &mut stream,
            "405 Method Not Allowed",
            "text/plain",
            b"",
            false,
        );
    }
    let path = target.split(['?', '#']).next().unwrap_or("/");
    match resolve(dir, mount, path) {
        Some(file) => match std::fs::read(&file) {
            Ok(body) => respond(&mut stream, "200 OK", mime(&file), &body, method == "GET"),
            Err(_) => not_found(&mut stream),
        },
        None if path == mount.trim_end_matches('/') => {
            // `/sub/app` → `/sub/app/`, so relative asset paths resolve inside the mount.
            let head = format!(
                "HTTP/1.1 301 Moved Permanently\r\nLocation: {mount}\r\nContent-Length: 0\r\nConnection: close\r\n\r\n"
            );
            stream.write_all(head.as_bytes())
        }
        None => not_found(&mut stream),
    }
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

fn not_found(stream: &mut TcpStream) -> std::io::Result<()> {
    respond(stream, "404 Not Found", "text/plain", b"not found", true)
}

fn respond(
    stream: &mut TcpStream,
    status: &str,
    content_type: &str,
    body: &[u8],
    with_body: bool,
) -> std::io::Result<()> {
    let head = format!(
        "HTTP/1.1 {status}\r\nContent-Type: {content_type}\r\nContent-Length: {}\r\nCache-Control: no-cache\r\nConnection: close\r\n\r\n",
        body.len()
    );
    stream.write_all(head.as_bytes())?;
    if with_body {
        stream.write_all(body)?;
    }
    stream.flush()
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
        use std::io::Read;
        let dir = std::env::temp_dir().join(format!("xtask-http-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("index.html"), "hello").unwrap();
        let server = StaticServer::bind("127.0.0.1:0", &dir, "/sub/").unwrap();
        let addr = server.addr();
        server.spawn();
        let get = |path: &str| {
            let mut s = TcpStream::connect(addr).unwrap();
            write!(s, "GET {path} HTTP/1.1\r\nHost: x\r\n\r\n").unwrap();
            let mut text = String::new();
            s.read_to_string(&mut text).unwrap();
            text
        };
        let ok = get("/sub/?x=1");
        assert!(ok.starts_with("HTTP/1.1 200 OK"), "{ok}");
        assert!(ok.ends_with("hello"));
        assert!(get("/sub").starts_with("HTTP/1.1 301"));
        assert!(get("/index.html").starts_with("HTTP/1.1 404"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
