//! Checks of the [`FeatureFusion`] contract, as the trait and the module doc of
//! [`crate::perception::fusion`] state it: maps already in the ego grid, the ego's first; a
//! cell of an agent takes part only when it is present and holds at least one point.

use super::fixtures::scene;
use crate::bev::FeatureMap;
use crate::perception::fusion::{observes, FeatureFusion};

/// The input lists of the checks, each starting with the ego's map: the ego alone, with each
/// warped neighbour (sparse ones included: only their dynamic cells sent), with all of them.
pub fn input_lists() -> Vec<Vec<FeatureMap>> {
    let scene = scene();
    let ego = scene.ego.front.features.clone();
    let warped = scene.warped_features();
    let sparse: Vec<FeatureMap> = scene
        .neighbours
        .iter()
        .zip(&warped)
        .map(|(n, w)| w.select_cells(&n.front.dynamic.indices()))
        .collect();
    let mut lists = vec![vec![ego.clone()]];
    for m in warped.iter().chain(&sparse) {
        lists.push(vec![ego.clone(), m.clone()]);
    }
    lists.push(std::iter::once(ego.clone()).chain(warped.iter().cloned()).collect());
    lists.push(std::iter::once(ego).chain(sparse).collect());
    lists
}

/// The fused map is a map of the ego's grid with the ego's channels, every buffer of its size,
/// every value finite (all inputs are).
pub fn output_has_the_ego_shape(fusion: &dyn FeatureFusion) {
    for (k, maps) in input_lists().iter().enumerate() {
        let (ego, out) = (&maps[0], fusion.fuse(maps));
        let name = fusion.name();
        assert_eq!(out.grid, ego.grid, "{name}: list {k}: grid");
        assert_eq!(out.channels, ego.channels, "{name}: list {k}: channels");
        assert_eq!(out.present.len(), ego.grid.num_cells(), "{name}: list {k}: presence flags");
        assert_eq!(out.data.len(), ego.grid.num_cells() * ego.channels, "{name}: list {k}: data");
        assert!(out.data.iter().all(|v| v.is_finite()), "{name}: list {k}: a non-finite value");
    }
}

/// Fusing the ego's map with no neighbour returns it unchanged (its cells without points hold
/// zeros, as the encoder makes them, so "taking no part" changes nothing either).
pub fn ego_alone_is_unchanged(fusion: &dyn FeatureFusion) {
    let ego = scene().ego.front.features.clone();
    let out = fusion.fuse(std::slice::from_ref(&ego));
    assert!(out == ego, "{}: fusing the ego's map alone changed it", fusion.name());
}

/// Cells that do not take part change nothing: a neighbour map with no present cell leaves the
/// result as it is, and wherever exactly one of two agents observes a cell, the fused cell is
/// that agent's map fused alone.
pub fn absent_cells_take_no_part(fusion: &dyn FeatureFusion) {
    let name = fusion.name();
    let ego = &scene().ego.front.features;
    let nothing = FeatureMap::empty(ego.grid, ego.channels);
    let alone = fusion.fuse(std::slice::from_ref(ego));
    assert!(
        fusion.fuse(&[ego.clone(), nothing]) == alone,
        "{name}: a neighbour without present cells changed the result"
    );
    for (k, maps) in input_lists().iter().enumerate().filter(|(_, m)| m.len() == 2) {
        let both = fusion.fuse(maps);
        let single: Vec<FeatureMap> =
            maps.iter().map(|m| fusion.fuse(std::slice::from_ref(m))).collect();
        for i in 0..ego.num_cells() {
            let obs = [observes(&maps[0], i), observes(&maps[1], i)];
            let Some(only) = (obs[0] != obs[1]).then(|| usize::from(obs[1])) else { continue };
            assert!(
                both.cell(i) == single[only].cell(i),
                "{name}: list {k}, cell {i}: only agent {only} observes it, fused {:?} != {:?}",
                both.cell(i),
                single[only].cell(i)
            );
        }
    }
}

/// Same maps, same fused map, bit for bit.
pub fn is_deterministic(fusion: &dyn FeatureFusion) {
    let name = fusion.name();
    assert!(!name.is_empty() && name == fusion.name(), "fusion name empty or changing");
    for (k, maps) in input_lists().iter().enumerate() {
        let again = maps.clone();
        assert!(fusion.fuse(maps) == fusion.fuse(&again), "{name}: list {k}: fusion changes");
    }
}
