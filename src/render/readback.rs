//! The one way data comes back from the GPU: a blocking form for the
//! command line, the bench and the tests, and an asynchronous one (map now,
//! collect on a later frame) for the viewer, which the browser needs: there a
//! map resolves only after control returns to the event loop.

use std::sync::Arc;
use std::sync::atomic::{AtomicU8, Ordering};
use std::time::Duration;

use super::RenderError;

/// The longest a blocking wait may take. Generous: lavapipe renders a
/// 16384² target slowly on two cores; a wait past this is reported, not hung on.
pub const WAIT_LIMIT: Duration = Duration::from_secs(120);

/// Waits until `submission` (or, with `None`, all submitted work) has finished.
pub fn wait(
    device: &wgpu::Device,
    submission: Option<wgpu::SubmissionIndex>,
) -> Result<(), RenderError> {
    match device.poll(wgpu::PollType::Wait {
        submission_index: submission,
        timeout: Some(WAIT_LIMIT),
    }) {
        Ok(_) => Ok(()),
        Err(wgpu::PollError::Timeout) => Err(RenderError::Timeout(WAIT_LIMIT)),
        Err(e) => Err(RenderError::Readback(e.to_string())),
    }
}

/// Maps a `MAP_READ` buffer, waits for it, and returns a copy of its bytes
/// (the buffer is unmapped again, ready for reuse).
pub fn read_blocking(
    device: &wgpu::Device,
    buffer: &wgpu::Buffer,
    submission: Option<wgpu::SubmissionIndex>,
) -> Result<Vec<u8>, RenderError> {
    let slice = buffer.slice(..);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    wait(device, submission)?;
    rx.recv_timeout(WAIT_LIMIT)
        .map_err(|e| RenderError::Readback(e.to_string()))?
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    let bytes = slice
        .get_mapped_range()
        .map_err(|e| RenderError::Readback(e.to_string()))?
        .to_vec();
    buffer.unmap();
    Ok(bytes)
}

const IDLE: u8 = 0;
const MAPPING: u8 = 1;
const MAPPED: u8 = 2;
const FAILED: u8 = 3;

/// A buffer read asynchronously: [`start`](Self::start) after the submit
/// that fills it, [`collect`](Self::collect) on later frames until it has
/// the bytes.
pub struct AsyncRead {
    buffer: wgpu::Buffer,
    state: Arc<AtomicU8>,
}

impl AsyncRead {
    /// Wraps a `MAP_READ` buffer, idle.
    pub fn new(buffer: wgpu::Buffer) -> Self {
        AsyncRead {
            buffer,
            state: Arc::new(AtomicU8::new(IDLE)),
        }
    }

    /// The buffer, to copy into before [`start`](Self::start).
    pub fn buffer(&self) -> &wgpu::Buffer {
        &self.buffer
    }

    /// Whether the buffer may be written (no read is under way).
    pub fn is_idle(&self) -> bool {
        self.state.load(Ordering::Acquire) == IDLE
    }

    /// Starts mapping, after the submit that fills the buffer.
    pub fn start(&self) {
        self.state.store(MAPPING, Ordering::Release);
        let state = self.state.clone();
        self.buffer
            .slice(..)
            .map_async(wgpu::MapMode::Read, move |r| {
                state.store(if r.is_ok() { MAPPED } else { FAILED }, Ordering::Release);
            });
    }

    /// The bytes once the map has finished (then the buffer is idle again);
    /// `None` while it is under way or idle. Never blocks.
    pub fn collect(&self, device: &wgpu::Device) -> Option<Result<Vec<u8>, RenderError>> {
        let _ = device.poll(wgpu::PollType::Poll);
        match self.state.load(Ordering::Acquire) {
            MAPPED => {
                let bytes = self
                    .buffer
                    .slice(..)
                    .get_mapped_range()
                    .map(|d| d.to_vec())
                    .map_err(|e| RenderError::Readback(e.to_string()));
                self.buffer.unmap();
                self.state.store(IDLE, Ordering::Release);
                Some(bytes)
            }
            FAILED => {
                // Free the buffer for the next frame instead of waiting forever.
                self.state.store(IDLE, Ordering::Release);
                Some(Err(RenderError::Readback(
                    "the buffer could not be mapped".into(),
                )))
            }
            _ => None,
        }
    }
}
