//! `treestep-bindgen IN.wasm OUT_DIR`: what `wasm-bindgen --target web
//! --no-typescript` does, through the same library.
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let [_, input, out] = &args[..] else {
        eprintln!("usage: treestep-bindgen IN.wasm OUT_DIR");
        std::process::exit(2);
    };
    let mut b = wasm_bindgen_cli_support::Bindgen::new();
    let made = b
        .web(true)
        .and_then(|b| {
            b.input_path(input)
                .typescript(false)
                .demangle(true)
                .omit_default_module_path(false)
                .generate(out)
        });
    if let Err(e) = made {
        eprintln!("error: {e:?}");
        std::process::exit(1);
    }
}
