//! A fixed workload (100 instances × 300 frames of the bench scenario) for profilers that
//! count instructions, whose figures are steady on a shared machine where timings are not:
//! `valgrind --tool=callgrind target/release-native/examples/frames`.

use gelenk_bench::{rig::production_document, Scenario};

fn main() {
    let doc = production_document();
    let mut scenario = Scenario::new(&doc, 100).expect("the bench rig has the scenario's animations");
    scenario.run(300);
    println!("checksum {}", scenario.checksum());
}
