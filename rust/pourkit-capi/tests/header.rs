//! The committed header `include/pourkit.h` is what cbindgen makes from the crate now: it is
//! made into a temporary file and compared. After changing the API, write it again with
//! `POURKIT_WRITE_HEADER=1 cargo test -p pourkit-capi --test header`.

use std::path::Path;
use std::process::Command;

#[test]
fn header_is_up_to_date() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let committed = crate_dir.join("include").join("pourkit.h");
    let fresh = std::env::temp_dir().join(format!("pourkit-{}.h", std::process::id()));
    let bindings = cbindgen::generate(crate_dir).expect("cbindgen makes the header");
    bindings.write_to_file(&fresh);
    if std::env::var_os("POURKIT_WRITE_HEADER").is_some() {
        std::fs::copy(&fresh, &committed).expect("header written");
    }
    let made = std::fs::read_to_string(&fresh).expect("made header read");
    let kept = std::fs::read_to_string(&committed).unwrap_or_default();
    if made != kept {
        let diff = Command::new("diff")
            .arg("-u")
            .arg(&committed)
            .arg(&fresh)
            .output()
            .map(|o| String::from_utf8_lossy(&o.stdout).into_owned())
            .unwrap_or_default();
        panic!(
            "{} is out of date (POURKIT_WRITE_HEADER=1 cargo test -p pourkit-capi --test header \
             writes it):\n{diff}",
            committed.display()
        );
    }
    std::fs::remove_file(&fresh).ok();
}
