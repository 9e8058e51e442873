# Builds the page with the pinned tools (the versions .ci/setup installs) and publishes dist/
# on GitHub Pages at https://USER.github.io/REPO/ on every push to main (Settings -> Pages ->
# Source: GitHub Actions). The build step is the one .ci/test runs (trunk build --release),
# with the project page's sub-path as the public URL. tests/e2e/pages.test.mjs checks this
# file: its jobs and steps, and that its tool versions are .ci/setup's.
name: Pages

on:
  push:
    branches: [main]
  workflow_dispatch:

permissions:
  contents: read
  pages: write
  id-token: write

concurrency:
  group: pages
  cancel-in-progress: false

env:
  RUST_VERSION: "1.95"
  TRUNK_VERSION: "0.21.14"
  WASM_BINDGEN_VERSION: "0.2.130"
  CARGO_TERM_COLOR: never

jobs:
  build:
    runs-on: ubuntu-latest
    steps:
      - name: Checkout
        uses: actions/checkout@v4

      - name: Rust toolchain with the wasm32 target
        run: |
          rustup toolchain install "$RUST_VERSION" --profile minimal --target wasm32-unknown-unknown
          rustup default "$RUST_VERSION"

      - name: Cache the tools
        id: tools
        uses: actions/cache@v4
        with:
          path: |
            ~/.cargo/bin/trunk
            ~/.cargo/bin/wasm-bindgen
            ~/.cargo/bin/wasm-bindgen-test-runner
          key: tools-${{ runner.os }}-rust${{ env.RUST_VERSION }}-trunk${{ env.TRUNK_VERSION }}-wasm-bindgen${{ env.WASM_BINDGEN_VERSION }}

      - name: Cache cargo
        uses: actions/cache@v4
        with:
          path: |
            ~/.cargo/registry/index
            ~/.cargo/registry/cache
            ~/.cargo/git/db
            target
          key: cargo-${{ runner.os }}-rust${{ env.RUST_VERSION }}-${{ hashFiles('Cargo.lock') }}
          restore-keys: cargo-${{ runner.os }}-rust${{ env.RUST_VERSION }}-

      - name: Install trunk and the wasm-bindgen CLI
        if: steps.tools.outputs.cache-hit != 'true'
        run: |
          cargo install --locked trunk --version "$TRUNK_VERSION"
          cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION"

      - name: Configure Pages
        uses: actions/configure-pages@v5

      - name: Build the page
        run: trunk build --release --public-url "/${{ github.event.repository.name }}/"

      - name: Upload dist/
        uses: actions/upload-pages-artifact@v3
        with:
          path: dist

  deploy:
    needs: build
    runs-on: ubuntu-latest
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - name: Deploy to GitHub Pages
        id: deployment
        uses: actions/deploy-pages@v4
