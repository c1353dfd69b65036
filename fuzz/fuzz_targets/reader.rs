//! The reader on arbitrary bytes: it must never panic, and every diagnostic's span must lie
//! inside the input.
#![no_main]

use clipsx_lang::SourceFile;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let file = SourceFile::from_bytes("fuzz.clp", data);
    let len = file.text().len() as u32;
    for diag in clipsx_lang::check_file(&file) {
        assert!(diag.span.start <= diag.span.end && diag.span.end <= len, "span out of input");
        let _ = clipsx_lang::diagnostic::render_clips(&diag, clipsx_lang::diagnostic::ClipsLocation::Loading(&file));
    }
    let (constructs, _) = clipsx_lang::parse_file(&file);
    for c in constructs {
        assert!(c.span.end <= len);
    }
    for range in clipsx_lang::command::batch_commands(file.text()) {
        assert!(range.end <= file.text().len());
    }
});
