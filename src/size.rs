//! Sizes in bytes as people write them, for messages such as the memory limit's refusals.

/// `bytes` for people: `36.0 GB`, `512.0 MB`, `1 GiB` for whole binary units.
pub fn human(bytes: u64) -> String {
    const GIB: u64 = 1 << 30;
    if bytes >= GIB && bytes.is_multiple_of(GIB) {
        return format!("{} GiB", bytes / GIB);
    }
    let units = [("GB", 1e9), ("MB", 1e6), ("kB", 1e3)];
    for (name, size) in units {
        if bytes as f64 >= size {
            return format!("{:.1} {name}", bytes as f64 / size);
        }
    }
    format!("{bytes} bytes")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_read_as_people_write_them() {
        assert_eq!(human(36_000_000_000), "36.0 GB");
        assert_eq!(human(1 << 30), "1 GiB");
        assert_eq!(human(8 << 30), "8 GiB");
        assert_eq!(human(512), "512 bytes");
    }
}
