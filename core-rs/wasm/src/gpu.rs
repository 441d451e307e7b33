//! One GPU device for every canvas of a page. [`Gpu`] owns the wgpu instance, adapter,
//! device and queue, the pipelines (one set per target format) and the projects'
//! textures (uploaded once per project and shared by every renderer drawing it); a
//! [`CanvasRenderer`](crate::CanvasRenderer) is made from it per canvas.
//!
//! - WebGPU: each canvas gets its own surface, configured with the shared device.
//! - WebGL2 (wgpu's GL backend, whose device belongs to one canvas's context; browsers
//!   cap WebGL contexts at about 16 per page): the device draws into one hidden "stage"
//!   canvas and each renderer copies its frame from there into its own canvas with a 2D
//!   context (`drawImage`, GPU to GPU in the browser). The stage grows to the largest
//!   canvas and each renderer draws into its top-left corner, so resizing stays cheap.
//!
//! Live objects are counted (renderers, surfaces, image sets, textures) so that tests
//! can see that disposing frees everything: [`Gpu::live_resources`].

use crate::Project;
use gelenk_model::Document;
use gelenk_render::gpu::{backend_name, GpuContext, ImageSet, PresentSurface, Renderer};
use gelenk_render::{Camera, Frame, RenderBackend, RenderError};
use std::cell::{Cell, RefCell};
use std::rc::{Rc, Weak};
use wasm_bindgen::prelude::*;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement, OffscreenCanvas};

/// Counts of live GPU objects, for leak checks.
#[derive(Default)]
pub(crate) struct Live {
    renderers: Cell<u32>,
    surfaces: Cell<u32>,
    image_sets: Cell<u32>,
    textures: Cell<u32>,
    texture_bytes: Cell<f64>,
}

/// What a [`Counted`] guard counts.
#[derive(Clone, Copy)]
pub(crate) enum Kind {
    Renderer,
    Surface,
}

/// Counts one live object from creation to drop.
pub(crate) struct Counted {
    live: Rc<Live>,
    kind: Kind,
}

impl Counted {
    pub(crate) fn new(live: &Rc<Live>, kind: Kind) -> Self {
        let cell = Self::cell(live, kind);
        cell.set(cell.get() + 1);
        Self { live: Rc::clone(live), kind }
    }

    fn cell(live: &Live, kind: Kind) -> &Cell<u32> {
        match kind {
            Kind::Renderer => &live.renderers,
            Kind::Surface => &live.surfaces,
        }
    }
}

impl Drop for Counted {
    fn drop(&mut self) {
        let cell = Self::cell(&self.live, self.kind);
        cell.set(cell.get().saturating_sub(1));
    }
}

/// A project's images on the device, shared by every renderer that draws the project;
/// the textures are destroyed when the last of them is dropped.
pub(crate) struct SharedImages {
    pub(crate) set: ImageSet,
    device: wgpu::Device,
    live: Rc<Live>,
}

impl Drop for SharedImages {
    fn drop(&mut self) {
        self.set.destroy();
        // wgpu's GL backend frees what finished work held (upload staging copies) only
        // when the device is polled: do it now rather than at the next frame's submit.
        let _ = self.device.poll(wgpu::PollType::Poll);
        let live = &self.live;
        live.image_sets.set(live.image_sets.get().saturating_sub(1));
        live.textures.set(live.textures.get().saturating_sub(self.set.len() as u32));
        live.texture_bytes.set((live.texture_bytes.get() - self.set.bytes() as f64).max(0.0));
    }
}

/// One cache entry: a document (weakly: it may be freed) and its uploaded images.
struct CachedImages {
    doc: Weak<Document>,
    format: wgpu::TextureFormat,
    images: Weak<SharedImages>,
}

/// The hidden canvas the WebGL2 build draws every frame into.
pub(crate) struct Stage {
    pub(crate) canvas: HtmlCanvasElement,
    pub(crate) surface: PresentSurface,
}

impl Stage {
    /// Grows the stage to hold `width × height` (it never shrinks: that would cost a
    /// reconfiguration whenever players of different sizes alternate).
    pub(crate) fn fit(&mut self, width: u32, height: u32) {
        let (w, h) = self.surface.size();
        if width > w || height > h {
            self.surface.resize(width.max(w), height.max(h));
        }
    }
}

/// What a page's renderers share.
pub(crate) struct Shared {
    pub(crate) context: RefCell<GpuContext>,
    /// The WebGL2 build's stage; `None` on WebGPU.
    pub(crate) stage: Option<RefCell<Stage>>,
    images: RefCell<Vec<CachedImages>>,
    pub(crate) live: Rc<Live>,
}

impl Shared {
    /// The project's images for renderers of `format`: uploaded on first use, then
    /// shared while any renderer holds them.
    /// Images the browser decoded are copied in from their bitmaps; one without its bitmap
    /// is an error.
    pub(crate) fn images(&self, project: &Project, format: wgpu::TextureFormat) -> Result<Rc<SharedImages>, JsError> {
        let doc = &project.doc;
        let mut cache = self.images.borrow_mut();
        // A Weak keeps its allocation, so a live entry's pointer cannot belong to a newer
        // document: pointer equality is identity.
        let found = cache
            .iter()
            .find(|c| c.format == format && Weak::ptr_eq(&c.doc, &Rc::downgrade(doc)))
            .and_then(|c| c.images.upgrade());
        if let Some(images) = found {
            return Ok(images);
        }
        cache.retain(|c| c.images.strong_count() > 0 && c.doc.strong_count() > 0);
        let mut context = self.context.borrow_mut();
        // Release what finished GPU work still holds before allocating more (GL backend).
        let _ = context.device().poll(wgpu::PollType::Poll);
        let set = context.upload_images(format, &doc.images);
        // The bitmaps are premultiplied. WebGPU converts to what the copy asks for; WebGL
        // takes an ImageBitmap as it is (its unpack flags do not apply), and wgpu refuses
        // to ask it for premultiplication.
        let premultiplied_alpha = context.backend() == wgpu::Backend::BrowserWebGpu;
        for (index, image) in doc.images.iter().enumerate().filter(|(_, image)| !image.is_decoded()) {
            let (Some(bitmap), Some(texture)) = (project.bitmap(index), set.texture(index)) else {
                set.destroy();
                return Err(JsError::new(&format!(
                    "image '{}' has no pixels yet: decode the project's images first (decodeImages in @gelenk/core)",
                    image.name
                )));
            };
            context.queue().copy_external_image_to_texture(
                &wgpu::CopyExternalImageSourceInfo {
                    source: wgpu::ExternalImageSource::ImageBitmap(bitmap),
                    origin: wgpu::Origin2d::ZERO,
                    flip_y: false,
                },
                wgpu::CopyExternalImageDestInfo {
                    texture,
                    mip_level: 0,
                    origin: wgpu::Origin3d::ZERO,
                    aspect: wgpu::TextureAspect::All,
                    color_space: wgpu::PredefinedColorSpace::Srgb,
                    premultiplied_alpha,
                },
                texture.size(),
            );
        }
        let device = context.device().clone();
        drop(context);
        let live = &self.live;
        live.image_sets.set(live.image_sets.get() + 1);
        live.textures.set(live.textures.get() + set.len() as u32);
        live.texture_bytes.set(live.texture_bytes.get() + set.bytes() as f64);
        let images = Rc::new(SharedImages { set, device, live: Rc::clone(live) });
        cache.push(CachedImages { doc: Rc::downgrade(doc), format, images: Rc::downgrade(&images) });
        Ok(images)
    }
}

/// The page's GPU: create it once per page (per wasm build) and make a
/// [`CanvasRenderer`](crate::CanvasRenderer) per canvas with `createRenderer`.
#[wasm_bindgen]
pub struct Gpu {
    shared: Rc<Shared>,
}

#[wasm_bindgen]
impl Gpu {
    /// Opens the adapter and device: WebGPU in the default build, WebGL2 (on a hidden
    /// canvas of its own) in the `webgl` build. Rejects when the browser has neither.
    pub async fn create() -> Result<Gpu, JsError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = if cfg!(feature = "webgl") { wgpu::Backends::GL } else { wgpu::Backends::BROWSER_WEBGPU };
        let instance = wgpu::Instance::new(desc);
        let live = Rc::new(Live::default());
        let shared = if cfg!(feature = "webgl") {
            let canvas: HtmlCanvasElement = web_sys::window()
                .and_then(|w| w.document())
                .ok_or_else(|| JsError::new("WebGL2 rendering needs a document"))?
                .create_element("canvas")
                .map_err(|_| JsError::new("could not create the WebGL2 stage canvas"))?
                .dyn_into()
                .map_err(|_| JsError::new("could not create the WebGL2 stage canvas"))?;
            let surface = instance
                .create_surface(wgpu::SurfaceTarget::Canvas(canvas.clone()))
                .map_err(|e| JsError::new(&format!("could not open WebGL2: {e}")))?;
            let context = GpuContext::new(instance, Some(&surface)).await.map_err(js_error)?;
            let surface = context.configure(surface, 1, 1).map_err(js_error)?;
            Shared {
                context: RefCell::new(context),
                stage: Some(RefCell::new(Stage { canvas, surface })),
                images: RefCell::new(Vec::new()),
                live,
            }
        } else {
            let context = GpuContext::new(instance, None).await.map_err(js_error)?;
            Shared { context: RefCell::new(context), stage: None, images: RefCell::new(Vec::new()), live }
        };
        Ok(Self { shared: Rc::new(shared) })
    }

    /// "WebGPU" or "WebGL2/GL".
    #[wasm_bindgen(getter)]
    pub fn backend(&self) -> String {
        backend_name(self.shared.context.borrow().backend()).into()
    }

    /// A renderer for `canvas` on this device, sized to its current `width × height`.
    /// On WebGPU the canvas gets a "webgpu" context, on WebGL2 a "2d" one; a canvas
    /// already holding another kind of context cannot be used.
    #[wasm_bindgen(js_name = createRenderer)]
    pub fn create_renderer(&self, canvas: HtmlCanvasElement) -> Result<crate::CanvasRenderer, JsError> {
        CanvasTarget::new(&self.shared, Canvas::Html(canvas)).map(crate::CanvasRenderer::with_target)
    }

    /// A renderer for an `OffscreenCanvas` (in a worker, or transferred from a page's
    /// canvas), sized to its `width × height`. WebGPU only: the WebGL2 build copies frames
    /// into page canvases, and needs a document.
    #[wasm_bindgen(js_name = createOffscreenRenderer)]
    pub fn create_offscreen_renderer(&self, canvas: OffscreenCanvas) -> Result<crate::CanvasRenderer, JsError> {
        CanvasTarget::new(&self.shared, Canvas::Offscreen(canvas)).map(crate::CanvasRenderer::with_target)
    }

    /// Counts of live GPU objects: `{ renderers, surfaces, imageSets, textures,
    /// textureBytes }`. Renderers and surfaces drop with `CanvasRenderer.free()`; a
    /// project's image set (its textures) when the last renderer drawing it is freed.
    #[wasm_bindgen(js_name = liveResources)]
    pub fn live_resources(&self) -> js_sys::Object {
        let live = &self.shared.live;
        let out = js_sys::Object::new();
        let set = |key: &str, value: f64| {
            let _ = js_sys::Reflect::set(&out, &key.into(), &value.into());
        };
        set("renderers", f64::from(live.renderers.get()));
        set("surfaces", f64::from(live.surfaces.get()));
        set("imageSets", f64::from(live.image_sets.get()));
        set("textures", f64::from(live.textures.get()));
        set("textureBytes", live.texture_bytes.get());
        out
    }
}

pub(crate) fn js_error(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

/// One canvas's side of the shared device: its renderer (sharing the pipelines), the
/// project's shared images, and where frames go.
pub(crate) struct CanvasTarget {
    shared: Rc<Shared>,
    renderer: Renderer,
    output: Output,
    /// The canvas's drawing buffer in pixels.
    size: (u32, u32),
    images: Option<Rc<SharedImages>>,
    _counted: Counted,
}

/// Where a renderer's frames go: a page's canvas, or an OffscreenCanvas (WebGPU only).
pub(crate) enum Canvas {
    Html(HtmlCanvasElement),
    Offscreen(OffscreenCanvas),
}

impl Canvas {
    fn size(&self) -> (u32, u32) {
        match self {
            Canvas::Html(c) => (c.width(), c.height()),
            Canvas::Offscreen(c) => (c.width(), c.height()),
        }
    }

    fn surface_target(&self) -> wgpu::SurfaceTarget<'static> {
        match self {
            Canvas::Html(c) => wgpu::SurfaceTarget::Canvas(c.clone()),
            Canvas::Offscreen(c) => wgpu::SurfaceTarget::OffscreenCanvas(c.clone()),
        }
    }

    /// The canvas's "webgpu" context, when it has one.
    fn webgpu_context(&self) -> Option<js_sys::Object> {
        match self {
            Canvas::Html(c) => c.get_context("webgpu").ok().flatten(),
            Canvas::Offscreen(c) => c.get_context("webgpu").ok().flatten(),
        }
    }
}

enum Output {
    /// WebGPU: the canvas's own surface on the shared device.
    Surface { surface: PresentSurface, canvas: Canvas, _counted: Counted },
    /// WebGL2: drawn on the shared stage, then copied into the canvas.
    Copy { context: CanvasRenderingContext2d },
}

impl CanvasTarget {
    pub(crate) fn new(shared: &Rc<Shared>, canvas: Canvas) -> Result<Self, JsError> {
        let size = canvas.size();
        let size = (size.0.max(1), size.1.max(1));
        let (output, format) = match &shared.stage {
            None => {
                let context = shared.context.borrow();
                let surface = context
                    .instance()
                    .create_surface(canvas.surface_target())
                    .map_err(|e| JsError::new(&format!("could not use the canvas: {e}")))?;
                let surface = context.configure(surface, size.0, size.1).map_err(js_error)?;
                let format = surface.format();
                (Output::Surface { surface, canvas, _counted: Counted::new(&shared.live, Kind::Surface) }, format)
            }
            Some(stage) => {
                let Canvas::Html(canvas) = canvas else {
                    return Err(JsError::new(
                        "the WebGL2 build draws into a page's canvases only: an OffscreenCanvas needs WebGPU",
                    ));
                };
                let context: CanvasRenderingContext2d =
                    canvas.get_context("2d").ok().flatten().and_then(|c| c.dyn_into().ok()).ok_or_else(|| {
                        JsError::new("could not use the canvas: it already has another kind of context")
                    })?;
                (Output::Copy { context }, stage.borrow().surface.format())
            }
        };
        let renderer = shared.context.borrow_mut().renderer(format);
        Ok(Self {
            shared: Rc::clone(shared),
            renderer,
            output,
            size,
            images: None,
            _counted: Counted::new(&shared.live, Kind::Renderer),
        })
    }

    pub(crate) fn backend(&self) -> wgpu::Backend {
        self.shared.context.borrow().backend()
    }

    /// How the canvas composites over the page: its surface's mode on WebGPU; on WebGL2
    /// the frame is copied into a "2d" canvas, which composites premultiplied.
    pub(crate) fn alpha_mode(&self) -> wgpu::CompositeAlphaMode {
        match &self.output {
            Output::Surface { surface, .. } => surface.alpha_mode(),
            Output::Copy { .. } => wgpu::CompositeAlphaMode::PreMultiplied,
        }
    }

    /// Draws the project's images, uploaded once per device and shared by every
    /// renderer of the same project.
    pub(crate) fn set_project(&mut self, project: &Project) -> Result<(), JsError> {
        let images = self.shared.images(project, self.renderer.format())?;
        self.renderer.use_images(&images.set);
        self.images = Some(images);
        Ok(())
    }

    pub(crate) fn size(&self) -> (u32, u32) {
        self.size
    }

    /// Resizes the drawing buffer; a no-op when the size is unchanged.
    pub(crate) fn resize(&mut self, width: u32, height: u32) {
        self.size = (width.max(1), height.max(1));
        if let Output::Surface { surface, .. } = &mut self.output {
            surface.resize(width, height);
        }
    }
}

impl RenderBackend for CanvasTarget {
    /// Draws one frame and shows it: on WebGPU into the canvas's surface; on WebGL2 on the
    /// shared stage, copied into the canvas in the same task.
    fn draw(&mut self, frame: &Frame<'_>) -> Result<(), RenderError> {
        match &mut self.output {
            Output::Surface { surface, .. } => surface.render(&mut self.renderer, frame),
            Output::Copy { context } => {
                let Some(stage) = &self.shared.stage else {
                    return Err(RenderError::Surface("the WebGL2 stage is missing".into()));
                };
                let mut stage = stage.borrow_mut();
                let (width, height) = self.size;
                stage.fit(width, height);
                let (stage_width, stage_height) = stage.surface.size();
                // The same view in the stage's top-left `width × height` pixels: shift the
                // centre by half the extra size, in world units.
                let camera = frame.camera;
                let ppu = camera.pixels_per_unit;
                let shift = |extra: u32| if ppu != 0.0 { extra as f32 / 2.0 / ppu } else { 0.0 };
                let staged = Camera {
                    center: [
                        camera.center[0] + shift(stage_width - width),
                        camera.center[1] - shift(stage_height - height),
                    ],
                    pixels_per_unit: ppu,
                    width: stage_width,
                    height: stage_height,
                };
                stage.surface.render(&mut self.renderer, &Frame { camera: &staged, ..*frame })?;
                // Same task as the draw: the stage's drawing buffer still holds the frame.
                let (w, h) = (f64::from(width), f64::from(height));
                context.clear_rect(0.0, 0.0, w, h);
                context
                    .draw_image_with_html_canvas_element_and_sw_and_sh_and_dx_and_dy_and_dw_and_dh(
                        &stage.canvas,
                        0.0,
                        0.0,
                        w,
                        h,
                        0.0,
                        0.0,
                        w,
                        h,
                    )
                    .map_err(|e| RenderError::Surface(format!("could not copy the frame into the canvas: {e:?}")))
            }
        }
    }
}

impl Drop for CanvasTarget {
    /// Unconfigures a WebGPU canvas, which releases its current texture and its hold on
    /// the device (wgpu leaves that to the garbage collector on the web).
    fn drop(&mut self) {
        if let Output::Surface { canvas, .. } = &self.output {
            if let Some(context) = canvas.webgpu_context() {
                let unconfigure = js_sys::Reflect::get(&context, &"unconfigure".into());
                if let Ok(f) = unconfigure.and_then(|f| f.dyn_into::<js_sys::Function>()) {
                    let _ = f.call0(&context);
                }
            }
        }
    }
}
