//! gmsh msh 4.1 reader on top of `mshio`.
//!
//! `mshio` 0.4.2 does not parse `$PhysicalNames`, and when the node tags of a file are
//! dense it drops them (it keeps a tag map only for sparse tags), leaving the tag of a
//! node implicit. The two are read here directly from the bytes (both are cheap), so
//! node tags are always the ones written in the file.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use crate::cell::CellKind;
use crate::error::{MeshError, Result};
use crate::mesh::{Cells, Group, Mesh};

pub(crate) fn read_msh(path: &Path) -> Result<Mesh> {
    let bytes = std::fs::read(path).map_err(|io| MeshError::Read {
        path: path.to_path_buf(),
        io,
    })?;
    parse_msh(&bytes, path)
}

/// The mesh in `bytes`, the content of the msh file `path` (which only names it in errors).
pub(crate) fn parse_msh(bytes: &[u8], path: &Path) -> Result<Mesh> {
    let format = |what: String| MeshError::Format {
        path: path.to_path_buf(),
        what,
    };
    let content = |what: String| MeshError::Content {
        path: path.to_path_buf(),
        what,
    };
    let header = check_header(bytes).map_err(format)?;
    check_section_counts(bytes, &header).map_err(format)?;
    let msh =
        mshio::parse_msh_bytes(bytes).map_err(|e| format(short_mshio_error(&e.to_string())))?;
    let names = physical_names(bytes).map_err(format)?;
    let tags = node_tags(bytes, &header).map_err(format)?;
    build(&msh, &names, &tags).map_err(content)
}

#[derive(Clone, Copy, Debug)]
struct Header {
    binary: bool,
    size_t: usize,
    little_endian: bool,
}

/// Checks `$MeshFormat` and returns what the node-tag scanner needs.
fn check_header(bytes: &[u8]) -> std::result::Result<Header, String> {
    let start = skip_ws(bytes, 0);
    let rest = &bytes[start..];
    if !rest.starts_with(b"$MeshFormat") {
        return Err("it does not start with $MeshFormat (is it a gmsh .msh file?)".into());
    }
    let line_end = |from: usize| {
        bytes[from..]
            .iter()
            .position(|&b| b == b'\n')
            .map(|p| from + p + 1)
            .unwrap_or(bytes.len())
    };
    let l1 = line_end(start);
    let l2 = line_end(l1);
    let line = String::from_utf8_lossy(&bytes[l1..l2]);
    let toks: Vec<&str> = line.split_whitespace().collect();
    if toks.len() < 3 {
        return Err(format!("bad $MeshFormat line '{}'", line.trim()));
    }
    if toks[0] != "4.1" {
        return Err(format!(
            "msh format version {}, porofrac reads version 4.1 only (write it with gmsh -format msh41)",
            toks[0]
        ));
    }
    let binary = toks[1] == "1";
    let size_t: usize = toks[2]
        .parse()
        .map_err(|_| format!("bad data size '{}' in $MeshFormat", toks[2]))?;
    if size_t != 4 && size_t != 8 {
        return Err(format!("unsupported size_t size {size_t} in $MeshFormat"));
    }
    let mut little_endian = true;
    if binary {
        let one = bytes.get(l2..l2 + 4).ok_or("truncated $MeshFormat")?;
        little_endian = match one {
            [1, 0, 0, 0] => true,
            [0, 0, 0, 1] => false,
            _ => return Err("bad binary endianness marker in $MeshFormat".into()),
        };
    }
    Ok(Header {
        binary,
        size_t,
        little_endian,
    })
}

/// Rejects a `$Nodes` or `$Elements` section whose header announces 0 nodes or elements.
///
/// mshio 0.4.2 computes `numNodes - 1` and `numElements - 1` from these headers, which
/// overflows on a count of 0 (a panic in builds with overflow checks, such as debug builds).
/// Every place where mshio can see such a section start is checked: the tag at the start of
/// the bytes or after whitespace, followed by a line break.
fn check_section_counts(bytes: &[u8], h: &Header) -> std::result::Result<(), String> {
    const SECTIONS: [(&[u8], &str); 2] = [
        (
            b"$Nodes",
            "$Nodes: the section header announces 0 nodes (expected: numEntityBlocks numNodes \
             minNodeTag maxNodeTag, with numNodes >= 1)",
        ),
        (
            b"$Elements",
            "$Elements: the section header announces 0 elements (expected: numEntityBlocks \
             numElements minElementTag maxElementTag, with numElements >= 1)",
        ),
    ];
    for (tag, message) in SECTIONS {
        let mut from = 0;
        while let Some(p) = bytes[from..].windows(tag.len()).position(|w| w == tag) {
            let p = from + p;
            from = p + 1;
            if p > 0 && !b" \t\r\n".contains(&bytes[p - 1]) {
                continue;
            }
            let after = &bytes[p + tag.len()..];
            let br = if after.starts_with(b"\n") {
                1
            } else if after.starts_with(b"\r\n") {
                2
            } else {
                continue;
            };
            let mut r = Reader {
                bytes,
                pos: p + tag.len() + br,
                h: *h,
            };
            // a header that does not read is left to mshio's messages
            if r.size_t().is_ok() && matches!(r.size_t(), Ok(0)) {
                return Err(message.to_string());
            }
        }
    }
    Ok(())
}

/// mshio's error text ends with a hex dump of the rest of the file: keep the message.
fn short_mshio_error(s: &str) -> String {
    let s = s.split("Hex dump").next().unwrap_or(s);
    let s = s.replace(['\n', '\t'], " ");
    let s = s.split_whitespace().collect::<Vec<_>>().join(" ");
    let mut s = s.trim_end_matches(',').to_string();
    if s.len() > 400 {
        let mut cut = 400;
        while !s.is_char_boundary(cut) {
            cut -= 1;
        }
        s.truncate(cut);
        s.push_str("...");
    }
    s
}

fn skip_ws(bytes: &[u8], mut i: usize) -> usize {
    while i < bytes.len() && bytes[i].is_ascii_whitespace() {
        i += 1;
    }
    i
}

/// Byte offset just past the line `$tag` (at a line start) searched from `from`.
fn find_section(bytes: &[u8], tag: &[u8], from: usize) -> Option<usize> {
    let mut i = from;
    while i + tag.len() <= bytes.len() {
        let p = i + bytes[i..].windows(tag.len()).position(|w| w == tag)?;
        let at_line_start = p == 0 || bytes[p - 1] == b'\n';
        let end = p + tag.len();
        let mut e = end;
        while e < bytes.len() && (bytes[e] == b'\r' || bytes[e] == b' ') {
            e += 1;
        }
        if at_line_start && (e == bytes.len() || bytes[e] == b'\n') {
            return Some((e + 1).min(bytes.len()));
        }
        i = p + 1;
    }
    None
}

/// `$PhysicalNames` (always ascii, also in binary files): (dim, tag) -> name.
fn physical_names(bytes: &[u8]) -> std::result::Result<HashMap<(usize, usize), String>, String> {
    let mut names = HashMap::new();
    // the section comes before $Entities/$Nodes; do not look into binary data after them
    let limit = find_section(bytes, b"$Entities", 0)
        .or_else(|| find_section(bytes, b"$Nodes", 0))
        .unwrap_or(bytes.len());
    let Some(start) = find_section(&bytes[..limit], b"$PhysicalNames", 0) else {
        return Ok(names);
    };
    let end = find_section(bytes, b"$EndPhysicalNames", start)
        .ok_or("$PhysicalNames without $EndPhysicalNames")?;
    let text = String::from_utf8_lossy(&bytes[start..end]);
    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
    let n: usize = lines
        .next()
        .and_then(|l| l.parse().ok())
        .ok_or("$PhysicalNames: bad count line")?;
    for _ in 0..n {
        let line = lines
            .next()
            .ok_or("$PhysicalNames: fewer names than announced")?;
        let bad = || format!("$PhysicalNames: bad line '{line}' (expected: dim tag \"name\")");
        let mut it = line.split_whitespace();
        let dim: usize = it.next().and_then(|t| t.parse().ok()).ok_or_else(bad)?;
        let tag: usize = it.next().and_then(|t| t.parse().ok()).ok_or_else(bad)?;
        let (Some(a), Some(b)) = (line.find('"'), line.rfind('"')) else {
            return Err(bad());
        };
        if b <= a {
            return Err(bad());
        }
        names.insert((dim, tag), line[a + 1..b].to_string());
    }
    Ok(names)
}

/// The node tags of each `$Nodes` entity block, in file order.
fn node_tags(bytes: &[u8], h: &Header) -> std::result::Result<Vec<Vec<u64>>, String> {
    let from = find_section(bytes, b"$EndEntities", 0).unwrap_or(0);
    let Some(start) = find_section(bytes, b"$Nodes", from) else {
        return Ok(Vec::new());
    };
    let mut r = Reader {
        bytes,
        pos: start,
        h: *h,
    };
    let nblocks = r.size_t()?;
    let _num_nodes = r.size_t()?;
    let _min = r.size_t()?;
    let _max = r.size_t()?;
    // counts come from the file: reserve no more than its size
    let mut out = Vec::with_capacity((nblocks as usize).min(bytes.len()));
    for b in 0..nblocks {
        let entity_dim = r.int()?;
        let _entity_tag = r.int()?;
        let parametric = r.int()?;
        if parametric != 0 {
            return Err(format!(
                "$Nodes block {}: parametric nodes are not supported",
                b + 1
            ));
        }
        let n = r.size_t()? as usize;
        let mut tags = Vec::with_capacity(n.min(bytes.len()));
        for _ in 0..n {
            tags.push(r.size_t()?);
        }
        r.skip_floats(3 * n)?;
        let _ = entity_dim;
        out.push(tags);
    }
    Ok(out)
}

struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
    h: Header,
}

impl Reader<'_> {
    fn token(&mut self) -> std::result::Result<&str, String> {
        let s = skip_ws(self.bytes, self.pos);
        let mut e = s;
        while e < self.bytes.len() && !self.bytes[e].is_ascii_whitespace() {
            e += 1;
        }
        if e == s {
            return Err("$Nodes section is truncated".into());
        }
        self.pos = e;
        std::str::from_utf8(&self.bytes[s..e]).map_err(|_| "$Nodes: non-ascii token".to_string())
    }
    fn take(&mut self, n: usize) -> std::result::Result<&[u8], String> {
        let s = self.pos;
        let b = self
            .bytes
            .get(s..s + n)
            .ok_or("$Nodes section is truncated")?;
        self.pos += n;
        Ok(b)
    }
    fn size_t(&mut self) -> std::result::Result<u64, String> {
        if !self.h.binary {
            let t = self.token()?;
            return t.parse().map_err(|_| format!("$Nodes: bad integer '{t}'"));
        }
        let le = self.h.little_endian;
        let n = self.h.size_t;
        let b = self.take(n)?;
        Ok(if n == 8 {
            let a: [u8; 8] = b.try_into().expect("8 bytes");
            if le {
                u64::from_le_bytes(a)
            } else {
                u64::from_be_bytes(a)
            }
        } else {
            let a: [u8; 4] = b.try_into().expect("4 bytes");
            u64::from(if le {
                u32::from_le_bytes(a)
            } else {
                u32::from_be_bytes(a)
            })
        })
    }
    fn int(&mut self) -> std::result::Result<i64, String> {
        if !self.h.binary {
            let t = self.token()?;
            return t.parse().map_err(|_| format!("$Nodes: bad integer '{t}'"));
        }
        let le = self.h.little_endian;
        let a: [u8; 4] = self.take(4)?.try_into().expect("4 bytes");
        Ok(i64::from(if le {
            i32::from_le_bytes(a)
        } else {
            i32::from_be_bytes(a)
        }))
    }
    fn skip_floats(&mut self, n: usize) -> std::result::Result<(), String> {
        if self.h.binary {
            self.take(8 * n)?;
        } else {
            for _ in 0..n {
                self.token()?;
            }
        }
        Ok(())
    }
}

/// Node tag -> position in the file's node list.
enum TagMap {
    Dense { min: u64, pos: Vec<usize> },
    Sparse(HashMap<u64, usize>),
}

impl TagMap {
    fn new(tags: &[u64]) -> std::result::Result<TagMap, String> {
        let (Some(&min), Some(&max)) = (tags.iter().min(), tags.iter().max()) else {
            return Ok(TagMap::Dense {
                min: 0,
                pos: Vec::new(),
            });
        };
        // tags span the whole u64 range at most: a span that overflows is sparse
        let span = usize::try_from(max - min)
            .ok()
            .and_then(|s| s.checked_add(1))
            .filter(|&s| s <= 2 * tags.len() + 1024);
        if let Some(span) = span {
            let mut pos = vec![usize::MAX; span];
            for (i, &t) in tags.iter().enumerate() {
                let slot = &mut pos[(t - min) as usize];
                if *slot != usize::MAX {
                    return Err(format!("node tag {t} appears twice in $Nodes"));
                }
                *slot = i;
            }
            Ok(TagMap::Dense { min, pos })
        } else {
            let mut map = HashMap::with_capacity(tags.len());
            for (i, &t) in tags.iter().enumerate() {
                if map.insert(t, i).is_some() {
                    return Err(format!("node tag {t} appears twice in $Nodes"));
                }
            }
            Ok(TagMap::Sparse(map))
        }
    }
    fn get(&self, tag: u64) -> Option<usize> {
        match self {
            TagMap::Dense { min, pos } => {
                let i = tag.checked_sub(*min)? as usize;
                pos.get(i).copied().filter(|&p| p != usize::MAX)
            }
            TagMap::Sparse(m) => m.get(&tag).copied(),
        }
    }
}

type Msh = mshio::MshFile<u64, i32, f64>;

fn build(
    msh: &Msh,
    names: &HashMap<(usize, usize), String>,
    block_tags: &[Vec<u64>],
) -> std::result::Result<Mesh, String> {
    // --- nodes, in file order
    let mut coords_all: Vec<[f64; 3]> = Vec::new();
    let mut tags_all: Vec<u64> = Vec::new();
    if let Some(nodes) = &msh.data.nodes {
        if nodes.node_blocks.len() != block_tags.len() {
            return Err(format!(
                "$Nodes: {} entity blocks parsed but {} scanned (corrupt file?)",
                nodes.node_blocks.len(),
                block_tags.len()
            ));
        }
        for (b, tags) in nodes.node_blocks.iter().zip(block_tags) {
            if b.nodes.len() != tags.len() {
                return Err(
                    "$Nodes: node count mismatch in an entity block (corrupt file?)".into(),
                );
            }
            coords_all.extend(b.nodes.iter().map(|n| [n.x, n.y, n.z]));
            tags_all.extend_from_slice(tags);
        }
    }
    let tagmap = TagMap::new(&tags_all)?;

    // --- physical tags of entities: (dim, entity tag) -> physical tags
    let mut ent_phys: HashMap<(usize, i32), Vec<usize>> = HashMap::new();
    let mut geo_dim = 0usize;
    if let Some(e) = &msh.data.entities {
        let mut add = |dim: usize, tag: i32, phys: &[i32]| {
            // a negative physical tag means an orientation-reversed entity: same group
            let p: Vec<usize> = phys.iter().map(|t| t.unsigned_abs() as usize).collect();
            if !p.is_empty() {
                ent_phys.insert((dim, tag), p);
            }
        };
        for p in &e.points {
            add(0, p.tag, &p.physical_tags);
        }
        for c in &e.curves {
            add(1, c.tag, &c.physical_tags);
        }
        for s in &e.surfaces {
            add(2, s.tag, &s.physical_tags);
        }
        for v in &e.volumes {
            add(3, v.tag, &v.physical_tags);
        }
        geo_dim = if !e.volumes.is_empty() {
            3
        } else if !e.surfaces.is_empty() {
            2
        } else if !e.curves.is_empty() {
            1
        } else {
            0
        };
    }

    // --- element blocks
    let blocks: Vec<_> = msh
        .data
        .elements
        .iter()
        .flat_map(|e| e.element_blocks.iter())
        .filter(|b| !b.elements.is_empty())
        .collect();
    let mut kinds = Vec::with_capacity(blocks.len());
    for b in &blocks {
        let id = b.element_type as u32;
        let kind = CellKind::from_gmsh_type(id).ok_or_else(|| {
            format!(
                "unsupported element type {:?} (gmsh type {id}) in entity (dim {}, tag {}); \
                 porofrac supports point1, line2/3, tri3/6, tet4/10",
                b.element_type, b.entity_dim, b.entity_tag
            )
        })?;
        if kind.dim() as i32 != b.entity_dim {
            return Err(format!(
                "element type {kind} in an entity of dimension {}",
                b.entity_dim
            ));
        }
        kinds.push(kind);
    }
    let dim = kinds.iter().map(|k| k.dim()).max().unwrap_or(0);
    if dim == 0 {
        return Err("no volume cells (no elements of dimension 1, 2 or 3)".into());
    }
    if dim < geo_dim {
        return Err(format!(
            "no volume cells: the geometry has entities of dimension {geo_dim} but the file has \
             no {geo_dim}D elements (gmsh saves only elements in physical groups when there are \
             any: add a Physical {} for the domain)",
            if geo_dim == 3 { "Volume" } else { "Surface" }
        ));
    }
    let vol_kinds: Vec<CellKind> = {
        let mut v: Vec<CellKind> = kinds.iter().copied().filter(|k| k.dim() == dim).collect();
        v.sort();
        v.dedup();
        v
    };
    if vol_kinds.len() > 1 {
        let list: Vec<&str> = vol_kinds.iter().map(|k| k.name()).collect();
        return Err(format!(
            "mixed volume cell kinds {} (one kind per mesh; mesh with a single -order)",
            list.join(", ")
        ));
    }
    let kind = vol_kinds[0];
    let fkind = kind.facet_kind().expect("dim >= 1");

    // --- compact the nodes used by volume cells, by increasing tag
    let mut used = vec![false; coords_all.len()];
    let lookup = |tag: u64, what: &str| {
        tagmap
            .get(tag)
            .ok_or_else(|| format!("{what} refers to node tag {tag}, which is not in $Nodes"))
    };
    for (b, k) in blocks.iter().zip(&kinds) {
        if *k != kind {
            continue;
        }
        for e in &b.elements {
            for &t in &e.nodes {
                used[lookup(t, &format!("element {}", e.element_tag))?] = true;
            }
        }
    }
    let mut kept: Vec<usize> = (0..coords_all.len()).filter(|&p| used[p]).collect();
    kept.sort_by_key(|&p| tags_all[p]);
    let mut new_of_pos = vec![usize::MAX; coords_all.len()];
    for (i, &p) in kept.iter().enumerate() {
        new_of_pos[p] = i;
    }
    let coords: Vec<[f64; 3]> = kept.iter().map(|&p| coords_all[p]).collect();

    // --- cells, facets, groups
    let mut conn = Vec::new();
    let mut fconn = Vec::new();
    let mut group_entities: BTreeMap<(usize, usize), Vec<usize>> = BTreeMap::new();
    for (dim_, tag) in names.keys() {
        group_entities.entry((*dim_, *tag)).or_default();
    }
    let (mut ncell, mut nfacet) = (0usize, 0usize);
    for (b, &k) in blocks.iter().zip(&kinds) {
        let edim = b.entity_dim as usize;
        let phys = ent_phys
            .get(&(edim, b.entity_tag))
            .map_or(&[][..], |v| &v[..]);
        for &p in phys {
            group_entities.entry((edim, p)).or_default();
        }
        if edim == dim {
            for e in &b.elements {
                for &t in &e.nodes {
                    conn.push(new_of_pos[lookup(t, "element")?]);
                }
                for &p in phys {
                    group_entities
                        .get_mut(&(edim, p))
                        .expect("inserted")
                        .push(ncell);
                }
                ncell += 1;
            }
        } else if edim + 1 == dim {
            if k != fkind {
                return Err(format!(
                    "{k} elements on entity (dim {edim}, tag {}), but {kind} cells have {fkind} \
                     facets",
                    b.entity_tag
                ));
            }
            for e in &b.elements {
                for &t in &e.nodes {
                    let n = new_of_pos[lookup(t, "element")?];
                    if n == usize::MAX {
                        return Err(format!(
                            "{k} element {} (entity dim {edim}, tag {}) uses node tag {t}, which \
                             belongs to no {kind} cell",
                            e.element_tag, b.entity_tag
                        ));
                    }
                    fconn.push(n);
                }
                for &p in phys {
                    group_entities
                        .get_mut(&(edim, p))
                        .expect("inserted")
                        .push(nfacet);
                }
                nfacet += 1;
            }
        } else {
            if phys.is_empty() {
                continue;
            }
            for e in &b.elements {
                for &t in &e.nodes {
                    let n = new_of_pos[lookup(t, "element")?];
                    if n == usize::MAX {
                        let name = names
                            .get(&(edim, phys[0]))
                            .cloned()
                            .unwrap_or_else(|| phys[0].to_string());
                        return Err(format!(
                            "physical group '{name}' (dim {edim}) has node tag {t}, which belongs \
                             to no {kind} cell (embed the entity in the domain, e.g. \
                             Point{{..}} In Surface{{..}})"
                        ));
                    }
                    for &p in phys {
                        group_entities
                            .get_mut(&(edim, p))
                            .expect("inserted")
                            .push(n);
                    }
                }
            }
        }
    }
    let mut cells = Cells { kind, conn };
    orient(&mut cells, &coords, dim)?;
    let groups = group_entities
        .into_iter()
        .map(|((gdim, tag), entities)| Group {
            name: names
                .get(&(gdim, tag))
                .cloned()
                .unwrap_or_else(|| tag.to_string()),
            dim: gdim,
            tag,
            entities,
        })
        .collect();
    Mesh::build(
        coords,
        cells,
        Cells {
            kind: fkind,
            conn: fconn,
        },
        groups,
    )
}

/// Reorients volume cells to positive area (2D, xy plane) or volume (3D).
fn orient(cells: &mut Cells, x: &[[f64; 3]], dim: usize) -> std::result::Result<(), String> {
    if dim == 2 {
        let (lo, hi) = x
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p[2]), b.max(p[2]))
            });
        let size = x
            .iter()
            .fold(0.0f64, |s, p| s.max(p[0].abs()).max(p[1].abs()));
        if hi - lo > 1e-10 * size.max(1.0) {
            return Err(format!(
                "2D mesh is not in the xy plane (z from {lo} to {hi}); porofrac's 2D models lie \
                 in z = 0"
            ));
        }
    }
    let Some(perm) = cells.kind.flip_permutation() else {
        return Ok(());
    };
    let n = cells.kind.n_nodes();
    let mut tmp = vec![0usize; n];
    for c in cells.conn.chunks_exact_mut(n) {
        let s = signed_measure(dim, x, c);
        if s < 0.0 {
            tmp.copy_from_slice(c);
            for (i, &p) in perm.iter().enumerate() {
                c[i] = tmp[p];
            }
        }
    }
    Ok(())
}

/// Twice the signed area (2D) or six times the signed volume (3D) of the vertex simplex.
pub(crate) fn signed_measure(dim: usize, x: &[[f64; 3]], c: &[usize]) -> f64 {
    let d = |i: usize, k: usize| x[c[i]][k] - x[c[0]][k];
    match dim {
        2 => d(1, 0) * d(2, 1) - d(1, 1) * d(2, 0),
        3 => {
            let (a, b, e) = (
                [d(1, 0), d(1, 1), d(1, 2)],
                [d(2, 0), d(2, 1), d(2, 2)],
                [d(3, 0), d(3, 1), d(3, 2)],
            );
            a[0] * (b[1] * e[2] - b[2] * e[1]) - a[1] * (b[0] * e[2] - b[2] * e[0])
                + a[2] * (b[0] * e[1] - b[1] * e[0])
        }
        _ => 1.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_checks() {
        assert!(check_header(b"hello").unwrap_err().contains("$MeshFormat"));
        let e = check_header(b"$MeshFormat\n2.2 0 8\n$EndMeshFormat\n").unwrap_err();
        assert!(e.contains("version 2.2"), "{e}");
        let h = check_header(b"$MeshFormat\n4.1 0 8\n$EndMeshFormat\n").unwrap();
        assert!(!h.binary);
        let h = check_header(b"$MeshFormat\n4.1 1 8\n\x01\x00\x00\x00\n$EndMeshFormat\n").unwrap();
        assert!(h.binary && h.little_endian);
    }

    #[test]
    fn physical_names_with_spaces() {
        let b = b"$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n2\n1 2 \"left side\"\n2 1 \"rock\"\n$EndPhysicalNames\n$Entities\n";
        let n = physical_names(b).unwrap();
        assert_eq!(n[&(1, 2)], "left side");
        assert_eq!(n[&(2, 1)], "rock");
    }

    #[test]
    fn mshio_error_is_short() {
        let s = short_mshio_error("During parsing...\n\tin a,\n\tin b,\nan error occurred: X\nHex dump of the file at the error location:\n00000 aa bb");
        assert_eq!(s, "During parsing... in a, in b, an error occurred: X");
    }
}
