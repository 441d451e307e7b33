//! `gelenk simulate`: runs a scenario of mixer commands and time steps on a file and
//! prints the sampled poses, so pipelines (and our cross-runtime tests) can check what
//! the runtime does without a browser.

use gelenk_anim::{bone_mask, MixerEvent, PlayOptions, Source};
use gelenk_model::Document;
use gelenk_pose::{find_source, Instance};
use serde::Deserialize;
use serde_json::{json, Value};

/// One step of a scenario (JSON: `{"op": "set", ...}`).
#[derive(Debug, Deserialize)]
#[serde(tag = "op", rename_all = "camelCase", deny_unknown_fields)]
pub enum Step {
    /// Play an animation or blend space on a layer now.
    Set {
        layer: usize,
        name: String,
        #[serde(default = "yes", rename = "loop")]
        looping: bool,
        #[serde(default)]
        mix: f32,
        #[serde(default = "one")]
        speed: f32,
        #[serde(default)]
        start: f32,
        #[serde(default)]
        end: Option<f32>,
    },
    /// Queue one after the layer's current entry.
    Add {
        layer: usize,
        name: String,
        #[serde(default = "yes", rename = "loop")]
        looping: bool,
        #[serde(default)]
        mix: f32,
        #[serde(default)]
        delay: Option<f32>,
    },
    Clear {
        layer: usize,
    },
    Weight {
        layer: usize,
        value: f32,
    },
    Additive {
        layer: usize,
        value: bool,
    },
    /// Restrict a layer to bones (and their descendants with `recursive`); [] removes it.
    Mask {
        layer: usize,
        bones: Vec<String>,
        #[serde(default)]
        recursive: bool,
    },
    Parameter {
        name: String,
        value: f32,
    },
    Skin {
        name: Option<String>,
    },
    Seek {
        seconds: f32,
    },
    Advance {
        seconds: f32,
    },
    /// Record every bone's world matrix `[a, b, c, d, x, y]`.
    Sample,
}

fn yes() -> bool {
    true
}

fn one() -> f32 {
    1.0
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub steps: Vec<Step>,
}

/// Runs the scenario; the result lists the samples and the events, in order.
pub fn simulate(doc: &Document, scenario: &Scenario) -> Result<Value, String> {
    let mut instance = Instance::new(doc);
    let source =
        |name: &str| find_source(doc, name).ok_or_else(|| format!("no animation or blend space named '{name}'"));
    let mut samples = Vec::new();
    let mut events = Vec::new();
    for (i, step) in scenario.steps.iter().enumerate() {
        let mixer = instance.mixer_mut();
        match step {
            Step::Set { layer, name, looping, mix, speed, start, end } => {
                let options = PlayOptions { looping: *looping, mix: *mix, speed: *speed, start: *start, end: *end };
                mixer.set(doc, *layer, source(name)?, options);
            }
            Step::Add { layer, name, looping, mix, delay } => {
                let options = PlayOptions { looping: *looping, mix: *mix, ..PlayOptions::default() };
                mixer.add(doc, *layer, source(name)?, options, *delay);
            }
            Step::Clear { layer } => mixer.clear(*layer),
            Step::Weight { layer, value } => mixer.set_weight(*layer, *value),
            Step::Additive { layer, value } => mixer.set_additive(*layer, *value),
            Step::Mask { layer, bones, recursive } => {
                let roots = bones
                    .iter()
                    .map(|b| doc.bone_index(b).ok_or_else(|| format!("step {i}: no bone named '{b}'")))
                    .collect::<Result<Vec<_>, _>>()?;
                mixer.set_mask(*layer, (!roots.is_empty()).then(|| bone_mask(doc, &roots, *recursive)));
            }
            Step::Parameter { name, value } => {
                let p = doc.parameter_index(name).ok_or_else(|| format!("step {i}: no parameter named '{name}'"))?;
                mixer.set_parameter(p, *value);
            }
            Step::Skin { name } => {
                let skin = match name {
                    Some(n) => Some(doc.skin_index(n).ok_or_else(|| format!("step {i}: no skin named '{n}'"))?),
                    None => None,
                };
                instance.set_skin(skin);
            }
            Step::Seek { seconds } => mixer.seek(0, *seconds),
            Step::Advance { seconds } => {
                instance.advance(doc, *seconds);
                for event in instance.mixer().events() {
                    events.push(describe(doc, event));
                }
                instance.mixer_mut().clear_events();
            }
            Step::Sample => {
                instance.update(doc);
                let bones: Vec<[f32; 6]> =
                    instance.world_transforms().iter().map(|w| [w.a, w.b, w.c, w.d, w.x, w.y]).collect();
                samples.push(json!({ "step": i, "bones": bones }));
            }
        }
    }
    Ok(json!({ "samples": samples, "events": events }))
}

fn describe(doc: &Document, event: &MixerEvent) -> Value {
    match *event {
        MixerEvent::Event { layer, animation, key } => {
            let anim = &doc.animations[animation];
            let k = &anim.events[key];
            json!({"type": "event", "layer": layer, "animation": anim.name, "name": doc.events[k.event].name,
                   "int": k.int, "float": k.float, "string": k.string})
        }
        MixerEvent::Complete { layer, source } => {
            let name = match source {
                Source::Animation(i) => &doc.animations[i].name,
                Source::BlendSpace(i) => &doc.blend_spaces[i].name,
            };
            json!({"type": "complete", "layer": layer, "animation": name})
        }
    }
}
