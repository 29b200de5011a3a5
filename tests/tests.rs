//! The integration tests, one crate (ripgrep style): each file beside this one is a module, and
//! `common/` holds what several share (the binary, the explorer's test app and keys, the tmux
//! harness, the fuzz fixtures). One crate links the library once instead of once per file,
//! which was most of the test build time.

mod common;

mod bench_cli;
mod bench_explorer;
mod bench_figure;
mod cli_help;
mod docs_state_format;
mod engine_dynamics;
mod engine_hard_cases;
mod engine_lanes;
mod engine_lazy_trail;
mod engine_stability;
mod figure_resume;
mod figure_shards;
mod fuzz_config;
mod fuzz_scenario;
mod fuzz_state;
mod graph_bruteforce;
mod graph_export;
mod graph_preview;
mod graph_training;
mod inputs_fixtures;
mod inputs_interrupt;
mod inputs_kill_save;
mod inputs_limits;
mod inputs_pipe;
mod inputs_terminal;
mod layering;
mod protocol_effects;
mod replay_divergence;
mod replay_scenarios;
mod train_parity;
mod tui_author;
mod tui_compare;
mod tui_play;
mod tui_readable;
mod tui_render;
mod tui_seek;
mod tui_sweep;
mod tui_tmux;
mod tui_update;
