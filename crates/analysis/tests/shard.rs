//! Shard specs and the merge of shard results.

use analysis::{Shard, ShardError, ShardPart, merge};

fn parts(n: usize, count: usize) -> Vec<ShardPart<&'static str, usize>> {
    (1..=count)
        .map(|k| {
            let shard = Shard::new(k, count).unwrap();
            let range = shard.range(n);
            ShardPart {
                label: format!("part{k}"),
                header: "h",
                shard,
                points: range.clone().collect(),
                range,
            }
        })
        .collect()
}

#[test]
fn ranges_tile_the_points_in_order_and_are_balanced() {
    for n in [0usize, 1, 5, 7, 100, 1001] {
        for count in 1..=12 {
            let mut next = 0;
            let mut lens = Vec::new();
            for k in 1..=count {
                let r = Shard::new(k, count).unwrap().range(n);
                assert_eq!(r.start, next);
                next = r.end;
                lens.push(r.len());
            }
            assert_eq!(next, n);
            let (lo, hi) = (lens.iter().min().unwrap(), lens.iter().max().unwrap());
            assert!(hi - lo <= 1, "n {n} count {count}: {lens:?}");
        }
    }
}

#[test]
fn parse_accepts_k_of_n_and_names_bad_text() {
    assert_eq!(Shard::parse("3/8").unwrap(), Shard { index: 3, count: 8 });
    assert_eq!(" 1 / 1 ".trim().parse::<Shard>().unwrap(), Shard::WHOLE);
    assert_eq!(Shard::parse("3/8").unwrap().to_string(), "3/8");
    for bad in ["", "3", "3/", "/8", "a/8", "-1/8", "3/8/9", "1.5/4"] {
        let e = Shard::parse(bad).unwrap_err();
        assert!(matches!(e, ShardError::Syntax { .. }), "{bad}: {e:?}");
        assert!(e.to_string().contains(&format!("`{bad}`")), "{e}");
    }
    assert_eq!(
        Shard::parse("0/4").unwrap_err(),
        ShardError::IndexOutOfRange { index: 0, count: 4 }
    );
    assert_eq!(
        Shard::parse("5/4").unwrap_err(),
        ShardError::IndexOutOfRange { index: 5, count: 4 }
    );
    assert_eq!(Shard::parse("1/0").unwrap_err(), ShardError::ZeroCount);
    assert!(
        Shard::parse("5/4")
            .unwrap_err()
            .to_string()
            .contains("1..=4")
    );
}

#[test]
fn merge_returns_the_points_in_order_whatever_the_order_of_the_parts() {
    for count in [1, 3, 7] {
        let mut p = parts(50, count);
        p.reverse();
        let (h, points) = merge(p, 50).unwrap();
        assert_eq!(h, "h");
        assert_eq!(points, (0..50).collect::<Vec<_>>());
    }
}

#[test]
fn every_bad_set_is_refused_naming_the_part() {
    assert_eq!(
        merge(Vec::<ShardPart<(), ()>>::new(), 3).unwrap_err(),
        ShardError::NoParts
    );

    let mut p = parts(50, 3);
    p.remove(1);
    let e = merge(p, 50).unwrap_err();
    assert_eq!(e.to_string(), "missing shard(s): 2/3");

    let mut p = parts(50, 3);
    p.push(p[2].clone());
    p[3].label = "again".into();
    let e = merge(p, 50).unwrap_err();
    assert_eq!(e.to_string(), "shard 3/3 given twice: part3 and again");

    let mut p = parts(50, 3);
    p[1].header = "other";
    let e = merge(p, 50).unwrap_err();
    assert!(
        matches!(e, ShardError::HeaderMismatch { ref part, .. } if part == "part2"),
        "{e}"
    );

    let mut p = parts(50, 3);
    p[2] = parts(50, 4).remove(3);
    let e = merge(p, 50).unwrap_err();
    assert!(
        e.to_string().contains("part4 is a shard of 4, part1 of 3"),
        "{e}"
    );

    // overlapping: a part claims more than its shard's range
    let mut p = parts(50, 3);
    p[0].range = 0..20;
    p[0].points = (0..20).collect();
    let e = merge(p, 50).unwrap_err();
    assert!(matches!(e, ShardError::WrongRange { .. }), "{e}");
    assert!(
        e.to_string()
            .starts_with("part1: shard 1/3 covers points 0..16"),
        "{e}"
    );

    // truncated
    let mut p = parts(50, 3);
    p[1].points.pop();
    let e = merge(p, 50).unwrap_err();
    assert!(
        e.to_string()
            .contains("part2: 16 points where its range has 17"),
        "{e}"
    );

    // a split of another number of points
    let e = merge(parts(51, 3), 50).unwrap_err();
    assert!(matches!(e, ShardError::WrongRange { .. }), "{e}");
}
