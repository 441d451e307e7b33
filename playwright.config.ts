import { defineConfig } from "@playwright/test";

// Debian's Chromium (npx playwright install cannot download browsers here).
const executablePath = process.env.CHROMIUM_PATH ?? "/usr/bin/chromium";
const port = Number(process.env.GELENK_E2E_PORT ?? 5183);
const baseFlags = [
  "--no-sandbox",
  "--no-first-run",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
  "--disable-quic",
  "--enable-unsafe-swiftshader",
];
// WebGPU in headless Chromium without a GPU needs exactly these (see docs/ARCHITECTURE.md).
const webGpuFlags = [
  "--enable-unsafe-webgpu",
  "--enable-features=Vulkan",
  "--use-vulkan=swiftshader",
  "--use-angle=swiftshader",
];

export default defineConfig({
  testDir: "e2e",
  timeout: 60_000,
  fullyParallel: false,
  workers: 1,
  reporter: [["list"]],
  use: { baseURL: `http://127.0.0.1:${port}/`, viewport: { width: 960, height: 640 } },
  projects: [
    { name: "webgpu", use: { launchOptions: { executablePath, args: [...baseFlags, ...webGpuFlags] } } },
    { name: "webgl2", use: { launchOptions: { executablePath, args: [...baseFlags, "--use-angle=swiftshader"] } } },
  ],
  webServer: {
    command: `npx vite --config web/editor/vite.config.ts --port ${port} --strictPort --bypass-lock`,
    url: `http://127.0.0.1:${port}/`,
    reuseExistingServer: false,
    timeout: 60_000,
  },
});
