//! The ZIP container that Office files are (ECMA-376 part 2, the Open
//! Packaging Conventions): entries stored or deflated, in the order given,
//! every one dated 1980-01-01 00:00, so that the same parts give the same
//! bytes. No ZIP64: a deck is held far below 4 GB and 65,535 entries.
//!
//! [`read`] checks a file back the same way: every entry's local header
//! matches the central directory and its CRC matches its data.

/// The ZIP spec's CRC-32 (ISO 3309, as zlib's and PNG's).
pub fn crc32(data: &[u8]) -> u32 {
    static TABLE: std::sync::OnceLock<[u32; 256]> = std::sync::OnceLock::new();
    let table = TABLE.get_or_init(|| {
        let mut t = [0u32; 256];
        for (n, e) in t.iter_mut().enumerate() {
            let mut c = n as u32;
            for _ in 0..8 {
                c = if c & 1 != 0 { 0xEDB8_8320 ^ (c >> 1) } else { c >> 1 };
            }
            *e = c;
        }
        t
    });
    !data
        .iter()
        .fold(!0u32, |c, &b| table[((c ^ b as u32) & 0xFF) as usize] ^ (c >> 8))
}

/// The most entries a ZIP holds without ZIP64.
pub const MAX_ENTRIES: usize = u16::MAX as usize;

/// How an entry's data is kept.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Method {
    /// As it is (for data that is compressed already: PNG).
    Stored,
    /// Deflated (for XML).
    Deflated,
}

struct Entry {
    name: String,
    crc: u32,
    method: Method,
    packed: u32,
    size: u32,
    offset: u32,
}

/// A ZIP file being written into memory, an entry at a time.
#[derive(Default)]
pub struct Writer {
    out: Vec<u8>,
    entries: Vec<Entry>,
}

/// 1980-01-01 00:00 in MS-DOS form: (time, date).
const DOS_TIME: (u16, u16) = (0, (1 << 5) | 1);

impl Writer {
    /// Adds `data` as `name` (a path with `/`, no leading slash). Errors
    /// past what a ZIP without ZIP64 can hold.
    pub fn add(&mut self, name: &str, data: &[u8], method: Method) -> Result<(), String> {
        let packed_data;
        let packed: &[u8] = match method {
            Method::Stored => data,
            Method::Deflated => {
                packed_data = miniz_oxide::deflate::compress_to_vec(data, 6);
                &packed_data
            }
        };
        let too_big = || format!("{name}: over the 4 GB a ZIP without ZIP64 holds");
        let size = u32::try_from(data.len()).map_err(|_| too_big())?;
        let packed_len = u32::try_from(packed.len()).map_err(|_| too_big())?;
        let offset = u32::try_from(self.out.len()).map_err(|_| too_big())?;
        if self.entries.len() >= MAX_ENTRIES {
            return Err(format!(
                "{name}: a ZIP without ZIP64 holds at most {MAX_ENTRIES} entries"
            ));
        }
        let e = Entry {
            name: name.to_string(),
            crc: crc32(data),
            method,
            packed: packed_len,
            size,
            offset,
        };
        let o = &mut self.out;
        o.extend_from_slice(&0x0403_4b50u32.to_le_bytes());
        head(o, &e);
        o.extend_from_slice(e.name.as_bytes());
        o.extend_from_slice(packed);
        self.entries.push(e);
        Ok(())
    }

    /// Adds every entry of `other` after this one's, as they are.
    pub fn append(&mut self, other: Writer) -> Result<(), String> {
        let shift = u32::try_from(self.out.len()).map_err(|_| "the ZIP is over 4 GB".to_string())?;
        if self.entries.len() + other.entries.len() > MAX_ENTRIES {
            return Err(format!("a ZIP without ZIP64 holds at most {MAX_ENTRIES} entries"));
        }
        for mut e in other.entries {
            e.offset = e
                .offset
                .checked_add(shift)
                .ok_or_else(|| "the ZIP is over 4 GB".to_string())?;
            self.entries.push(e);
        }
        self.out.extend_from_slice(&other.out);
        Ok(())
    }

    /// The whole file: the entries, their central directory and its end.
    pub fn finish(mut self) -> Result<Vec<u8>, String> {
        let start = self.out.len();
        for e in &self.entries {
            let o = &mut self.out;
            o.extend_from_slice(&0x0201_4b50u32.to_le_bytes());
            o.extend_from_slice(&20u16.to_le_bytes()); // made by: MS-DOS, 2.0
            head(o, e);
            o.extend_from_slice(&[0; 6]); // comment length, disk, internal attributes
            o.extend_from_slice(&0u32.to_le_bytes()); // external attributes
            o.extend_from_slice(&e.offset.to_le_bytes());
            o.extend_from_slice(e.name.as_bytes());
        }
        let size = u32::try_from(self.out.len() - start).map_err(|_| "the ZIP's directory is over 4 GB".to_string())?;
        let start = u32::try_from(start).map_err(|_| "the ZIP is over 4 GB".to_string())?;
        let n = self.entries.len() as u16;
        let o = &mut self.out;
        o.extend_from_slice(&0x0605_4b50u32.to_le_bytes());
        o.extend_from_slice(&[0; 4]); // this disk, the directory's disk
        o.extend_from_slice(&n.to_le_bytes());
        o.extend_from_slice(&n.to_le_bytes());
        o.extend_from_slice(&size.to_le_bytes());
        o.extend_from_slice(&start.to_le_bytes());
        o.extend_from_slice(&0u16.to_le_bytes()); // comment length
        Ok(self.out)
    }
}

/// What a local header and a directory entry share, from "version needed"
/// to "extra field length".
fn head(o: &mut Vec<u8>, e: &Entry) {
    o.extend_from_slice(&20u16.to_le_bytes()); // version needed: 2.0
    o.extend_from_slice(&0u16.to_le_bytes()); // flags
    let method: u16 = match e.method {
        Method::Stored => 0,
        Method::Deflated => 8,
    };
    o.extend_from_slice(&method.to_le_bytes());
    o.extend_from_slice(&DOS_TIME.0.to_le_bytes());
    o.extend_from_slice(&DOS_TIME.1.to_le_bytes());
    o.extend_from_slice(&e.crc.to_le_bytes());
    o.extend_from_slice(&e.packed.to_le_bytes());
    o.extend_from_slice(&e.size.to_le_bytes());
    o.extend_from_slice(&(e.name.len() as u16).to_le_bytes());
    o.extend_from_slice(&0u16.to_le_bytes()); // extra field length
}

/// The entries of a whole ZIP file, by name, with their data, if every one
/// of them reads back (headers agreeing, CRCs matching) and the file ends
/// with its directory's end record. `None` for anything else.
pub fn read(b: &[u8]) -> Option<Vec<(String, Vec<u8>)>> {
    let u16_at = |at: usize| b.get(at..at + 2).map(|s| u16::from_le_bytes([s[0], s[1]]));
    let u32_at = |at: usize| b.get(at..at + 4).map(|s| u32::from_le_bytes([s[0], s[1], s[2], s[3]]));
    // The end record, with no comment: the last 22 bytes.
    let end = b.len().checked_sub(22)?;
    if u32_at(end)? != 0x0605_4b50 || u16_at(end + 20)? != 0 {
        return None;
    }
    let n = u16_at(end + 10)? as usize;
    let (size, start) = (u32_at(end + 12)? as usize, u32_at(end + 16)? as usize);
    if start.checked_add(size)? != end {
        return None;
    }
    let mut at = start;
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        if u32_at(at)? != 0x0201_4b50 {
            return None;
        }
        let (method, crc) = (u16_at(at + 10)?, u32_at(at + 16)?);
        let (packed, size) = (u32_at(at + 20)? as usize, u32_at(at + 24)? as usize);
        let (name_len, extra, comment) = (u16_at(at + 28)? as usize, u16_at(at + 30)?, u16_at(at + 32)?);
        let offset = u32_at(at + 42)? as usize;
        let name = b.get(at + 46..at + 46 + name_len)?;
        // Its local header says the same, and its data lies before the directory.
        let local = b.get(offset..offset + 30)?;
        if u32_at(offset)? != 0x0403_4b50 || local[8..26] != b[at + 10..at + 28] || u16_at(offset + 28)? != 0 {
            return None;
        }
        if b.get(offset + 30..offset + 30 + name_len)? != name || extra != 0 || comment != 0 {
            return None;
        }
        let data_at = offset + 30 + name_len;
        let raw = b.get(data_at..data_at.checked_add(packed).filter(|&e| e <= start)?)?;
        let data = match method {
            0 => raw.to_vec(),
            8 => miniz_oxide::inflate::decompress_to_vec_with_limit(raw, size).ok()?,
            _ => return None,
        };
        if data.len() != size || crc32(&data) != crc {
            return None;
        }
        out.push((String::from_utf8(name.to_vec()).ok()?, data));
        at += 46 + name_len;
    }
    (at == end).then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_crc_is_zlibs() {
        assert_eq!(crc32(b""), 0);
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }

    #[test]
    fn what_is_written_reads_back_and_a_changed_byte_does_not() {
        let mut w = Writer::default();
        let xml = "<a>".repeat(500);
        w.add("a/b.xml", xml.as_bytes(), Method::Deflated).unwrap();
        let mut more = Writer::default();
        more.add("c.png", b"\x89PNG stored", Method::Stored).unwrap();
        w.append(more).unwrap();
        let bytes = w.finish().unwrap();
        let back = read(&bytes).unwrap();
        assert_eq!(back[0], ("a/b.xml".to_string(), xml.into_bytes()));
        assert_eq!(back[1], ("c.png".to_string(), b"\x89PNG stored".to_vec()));
        for i in [40, bytes.len() / 2, bytes.len() - 30] {
            let mut bad = bytes.clone();
            bad[i] ^= 1;
            assert!(read(&bad).is_none(), "byte {i} changed and still read");
        }
        assert!(read(&bytes[..bytes.len() - 1]).is_none());
    }
}
