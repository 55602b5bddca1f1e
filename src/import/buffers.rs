//! Buffers: the GLB chunk, `data:` URIs, files beside a `.gltf` (confined to
//! its folder, [`super::read`]), and meshopt-compressed views decoded.
//!
//! Every buffer's bytes are held once: a decoded `Vec` is moved into its
//! [`Bytes`], never copied, so what the budget counts is what is held (a
//! copy made while the first still lived was uncounted: issue 24, item 7).

use super::*;

/// One buffer's bytes. Buffers that name the same source share them: the
/// GLB chunk is never copied, and an external file is read once. An `Arc`
/// of the `Vec` itself, so that making one moves the bytes instead of
/// copying them (`Arc<[u8]>::from(Vec)` copies).
pub(super) type Bytes = Arc<Vec<u8>>;

/// The buffers' bytes, each source read once and every byte counted against
/// the load's budget before it is read or decoded.
pub(super) fn load_buffers(
    doc: &gltf::Document,
    blob: Option<Vec<u8>>,
    file: &str,
    resources: &Resources,
    budget: &mut Budget,
    compression: &Compression,
) -> Result<Vec<Bytes>, LoadError> {
    let invalid = invalid_in(file);
    let blob: Option<Bytes> = blob.map(Arc::new);
    if let Some(b) = &blob {
        budget
            .spend(b.len() as u64, || "the GLB binary chunk".into())
            .map_err(|e| invalid(e.0))?;
    }
    let mut files = Files {
        read: HashMap::new(),
        wanted: declared_lengths(doc, resources, compression),
    };
    let mut out = Vec::new();
    let mut placeholders: Vec<(usize, Vec<u8>)> = Vec::new();
    for b in doc.buffers() {
        if compression.placeholders.contains(&b.index()) {
            // Zeros until the compressed views are decoded into it.
            let len = b.length() as u64;
            budget
                .spend(len, || {
                    format!(
                        "buffer {} (decoded from EXT_meshopt_compression)",
                        b.index()
                    )
                })
                .map_err(|e| invalid(e.0))?;
            placeholders.push((b.index(), vec![0; len as usize]));
            out.push(Bytes::default());
            continue;
        }
        let data = match b.source() {
            gltf::buffer::Source::Bin => blob.clone().ok_or_else(|| {
                invalid(format!(
                    "buffer {} refers to the GLB binary chunk, but there is none",
                    b.index()
                ))
            })?,
            gltf::buffer::Source::Uri(uri) => match uri.strip_prefix("data:") {
                Some(rest) => Arc::new(
                    data_uri(rest, &format!("buffer {}", b.index()), budget)
                        .map_err(|e| invalid(e.0))?,
                ),
                None => external_buffer(uri, b.index(), file, resources, budget, &mut files)?,
            },
        };
        if (data.len() as u64) < b.length() as u64 {
            return Err(invalid(format!(
                "buffer {} declares {} bytes but holds {}",
                b.index(),
                b.length(),
                data.len()
            )));
        }
        out.push(data);
    }
    for c in &compression.views {
        decode_view(doc, c, &out, &mut placeholders).map_err(|e| invalid(e.0))?;
    }
    for (i, data) in placeholders {
        // Moved, not copied: the decoded bytes are held once.
        out[i] = Arc::new(data);
    }
    Ok(out)
}

/// The external files buffers name: those read so far, and how many bytes
/// of each the buffers that name it declare (the most of them).
pub(super) struct Files {
    pub(super) read: HashMap<std::path::PathBuf, Bytes>,
    pub(super) wanted: HashMap<std::path::PathBuf, u64>,
}

/// For each external file a buffer names, the most bytes any buffer naming
/// it declares: the file is read once, up to that, however long it is. A
/// URI that does not resolve is left out here and refused with its name
/// when its buffer is read.
pub(super) fn declared_lengths(
    doc: &gltf::Document,
    resources: &Resources,
    compression: &Compression,
) -> HashMap<std::path::PathBuf, u64> {
    let mut wanted = HashMap::new();
    let Resources::Dir(dir) = resources else {
        return wanted;
    };
    for b in doc.buffers() {
        if compression.placeholders.contains(&b.index()) {
            continue;
        }
        if let gltf::buffer::Source::Uri(uri) = b.source()
            && !uri.starts_with("data:")
            && let Ok(path) = read::confined(dir, uri)
        {
            let most = wanted.entry(path).or_insert(0u64);
            *most = (*most).max(b.length() as u64);
        }
    }
    wanted
}

/// Buffer `index`'s external file: read once, at most the bytes the
/// buffers naming it declare ([`declared_lengths`]), counted before it is read.
pub(super) fn external_buffer(
    uri: &str,
    index: usize,
    file: &str,
    resources: &Resources,
    budget: &mut Budget,
    files: &mut Files,
) -> Result<Bytes, LoadError> {
    let what = format!("buffer {index}");
    let (path, io) = confine(uri, &what, file, resources)?;
    if let Some(bytes) = files.read.get(&path) {
        return Ok(bytes.clone());
    }
    let declared = files.wanted.get(&path).copied().unwrap_or(0);
    if declared > MAX_FILE_BYTES {
        return Err(io(format!(
            "its buffers declare {declared} bytes, more than the {MAX_FILE_BYTES} read of a file"
        )));
    }
    budget
        .spend(declared, || what.clone())
        .map_err(|e| io(e.0))?;
    let bytes: Bytes = Arc::new(read::read_prefix(&path, declared).map_err(|e| io(e.to_string()))?);
    files.read.insert(path, bytes.clone());
    Ok(bytes)
}

/// Decodes one compressed view into its placeholder parent (a view whose
/// parent has bytes of its own is read from those, as any loader would).
pub(super) fn decode_view(
    doc: &gltf::Document,
    c: &Compressed,
    buffers: &[Bytes],
    placeholders: &mut [(usize, Vec<u8>)],
) -> Result<(), Invalid> {
    let at = |what: String| {
        Invalid(format!(
            "buffer view {}: EXT_meshopt_compression {what}",
            c.view
        ))
    };
    let view = doc
        .views()
        .nth(c.view)
        .ok_or_else(|| at("names no view".into()))?;
    let Some((_, parent)) = placeholders
        .iter_mut()
        .find(|(i, _)| *i == view.buffer().index())
    else {
        return Ok(());
    };
    if c.count.checked_mul(c.stride) != Some(view.length() as u64) {
        return Err(at(format!(
            "holds {} × {} bytes, but the view is {} bytes",
            c.count,
            c.stride,
            view.length()
        )));
    }
    let source = buffers
        .get(c.buffer)
        .and_then(|b| {
            let start = usize::try_from(c.offset).ok()?;
            b.get(start..start.checked_add(usize::try_from(c.length).ok()?)?)
        })
        .ok_or_else(|| {
            at(format!(
                "reads bytes {}+{} of buffer {}, which it does not hold",
                c.offset, c.length, c.buffer
            ))
        })?;
    let end = view.offset().checked_add(view.length());
    let target = end
        .and_then(|end| parent.get_mut(view.offset()..end))
        .ok_or_else(|| at(format!("writes past buffer {}", view.buffer().index())))?;
    super::meshopt::decode(
        c.mode,
        c.filter,
        c.count as usize,
        c.stride as usize,
        source,
        target,
    )
    .map_err(|e| at(e.0))
}

/// A `data:` URI's payload, decoded after its decoded size is budgeted.
/// `what` names its owner in errors ("buffer 2", "image 0").
pub(super) fn data_uri(rest: &str, what: &str, budget: &mut Budget) -> Result<Vec<u8>, Invalid> {
    let (meta, payload) = rest
        .split_once(',')
        .ok_or_else(|| Invalid(format!("{what}: data URI has no ',' before its payload")))?;
    if !meta.ends_with(";base64") {
        return Err(Invalid(format!(
            "{what}: data URI is not base64 (\"data:{}…\"); only base64 is supported",
            printable(&meta.chars().take(40).collect::<String>())
        )));
    }
    budget.spend(payload.len() as u64 / 4 * 3, || {
        format!("{what}'s data URI")
    })?;
    base64::engine::general_purpose::STANDARD
        .decode(payload)
        .map_err(|e| Invalid(format!("{what}: data URI is not valid base64: {e}")))
}

/// Makes [`LoadError::Io`]s about reading `what` (`uri`).
pub(super) type IoError = Box<dyn Fn(String) -> LoadError>;

/// The path `uri` names beside the model (confined to its folder), and a
/// maker of errors about reading it as `what`.
pub(super) fn confine(
    uri: &str,
    what: &str,
    file: &str,
    resources: &Resources,
) -> Result<(std::path::PathBuf, IoError), LoadError> {
    let Resources::Dir(dir) = resources else {
        return Err(LoadError::Invalid {
            file: file.to_string(),
            reason: format!(
                "{what} is the external file {}; load a .glb or a .gltf with embedded data instead",
                printable(uri)
            ),
        });
    };
    let (file, what) = (file.to_string(), format!("{what} ({})", printable(uri)));
    let io: IoError = Box::new(move |reason: String| LoadError::Io {
        file: file.clone(),
        what: what.clone(),
        reason,
    });
    let path = read::confined(dir, uri).map_err(|e| io(e.to_string()))?;
    Ok((path, io))
}

/// An external image (`what`): confined to the model's folder, a regular
/// file, read whole within the budget (an image declares no length).
pub(super) fn external(
    uri: &str,
    what: &str,
    file: &str,
    resources: &Resources,
    budget: &mut Budget,
) -> Result<Bytes, LoadError> {
    let (path, io) = confine(uri, what, file, resources)?;
    let limit = MAX_FILE_BYTES.min(budget.left());
    let bytes: Bytes = match read::read_regular(&path, limit) {
        Err(read::ReadError::TooLarge(_)) if limit < MAX_FILE_BYTES => {
            return Err(io(format!(
                "it would take the load past its {}-byte budget",
                budget.limit
            )));
        }
        other => Arc::new(other.map_err(|e| io(e.to_string()))?),
    };
    budget
        .spend(bytes.len() as u64, || what.to_string())
        .map_err(|e| io(e.0))?;
    Ok(bytes)
}
