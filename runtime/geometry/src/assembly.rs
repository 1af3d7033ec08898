//! Assemblies: a tree of parts, each node keeping its own mass properties.
//!
//! Invariants:
//! - every node stores `own` (its own solid, in its own frame: zero for a pure group)
//!   and `total` (own plus all descendants, in its own frame);
//! - `total` of every node is up to date after every public call: changing a part's
//!   properties or placement recomputes that node's ancestors only, never its siblings
//!   (the seed's point: "a change to one element does not affect the others").
//!
//! Placements are rigid (rotation and translation): mass properties of a scaled part
//! come from its scaled mesh, not from a scaled tensor.

use crate::mass::MassProperties;
use nalgebra::Isometry3;

/// Index of a node in an [`Assembly`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct NodeId(usize);

#[derive(Clone, Debug)]
struct Node {
    name: String,
    parent: Option<NodeId>,
    /// Pose of this node's frame in its parent's frame.
    placement: Isometry3<f64>,
    own: MassProperties,
    total: MassProperties,
    children: Vec<NodeId>,
}

/// A tree of parts with cached, incrementally updated mass properties.
#[derive(Clone, Debug, Default)]
pub struct Assembly {
    nodes: Vec<Node>,
}

impl Assembly {
    pub fn new() -> Assembly {
        Assembly::default()
    }

    /// Add a node under `parent` (or as a root) with its own properties (in its own
    /// frame) and its placement in the parent's frame.
    pub fn add(
        &mut self,
        parent: Option<NodeId>,
        name: impl Into<String>,
        placement: Isometry3<f64>,
        own: MassProperties,
    ) -> NodeId {
        let id = NodeId(self.nodes.len());
        let parent = parent.filter(|p| p.0 < self.nodes.len());
        self.nodes.push(Node {
            name: name.into(),
            parent,
            placement,
            own,
            total: own,
            children: Vec::new(),
        });
        if let Some(p) = parent {
            self.nodes[p.0].children.push(id);
            self.refresh_from(p);
        }
        id
    }

    pub fn name(&self, id: NodeId) -> Option<&str> {
        self.nodes.get(id.0).map(|n| n.name.as_str())
    }

    pub fn children(&self, id: NodeId) -> &[NodeId] {
        self.nodes.get(id.0).map_or(&[], |n| n.children.as_slice())
    }

    /// The node's own properties (without its children), in its own frame.
    pub fn own(&self, id: NodeId) -> Option<MassProperties> {
        self.nodes.get(id.0).map(|n| n.own)
    }

    /// The node and everything below it, in the node's own frame.
    pub fn total(&self, id: NodeId) -> Option<MassProperties> {
        self.nodes.get(id.0).map(|n| n.total)
    }

    pub fn placement(&self, id: NodeId) -> Option<Isometry3<f64>> {
        self.nodes.get(id.0).map(|n| n.placement)
    }

    /// Replace a node's own properties; its ancestors are updated.
    pub fn set_own(&mut self, id: NodeId, own: MassProperties) {
        if let Some(n) = self.nodes.get_mut(id.0) {
            n.own = own;
            self.refresh_from(id);
        }
    }

    /// Move a node in its parent's frame; its ancestors are updated.
    pub fn set_placement(&mut self, id: NodeId, placement: Isometry3<f64>) {
        if let Some(n) = self.nodes.get_mut(id.0) {
            n.placement = placement;
            if let Some(p) = n.parent {
                self.refresh_from(p);
            }
        }
    }

    /// Recompute `total` of `id` and of each ancestor.
    fn refresh_from(&mut self, id: NodeId) {
        let mut current = Some(id);
        while let Some(c) = current {
            let node = &self.nodes[c.0]; // ids in the tree are always valid
            let mut parts = Vec::with_capacity(node.children.len() + 1);
            if node.own.mass != 0.0 || node.own.volume != 0.0 {
                parts.push(node.own);
            }
            for ch in &node.children {
                let child = &self.nodes[ch.0];
                parts.push(child.total.transformed(&child.placement));
            }
            let total = MassProperties::combine(&parts);
            self.nodes[c.0].total = total;
            current = self.nodes[c.0].parent;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives::cuboid;
    use nalgebra::{Matrix3, Translation3, UnitQuaternion, Vector3};

    fn cube() -> MassProperties {
        MassProperties::of_mesh(&cuboid(Vector3::new(1.0, 1.0, 1.0)).unwrap(), 1.0)
    }

    #[test]
    fn changing_one_part_updates_the_assembly_only_through_its_ancestors() {
        let mut a = Assembly::new();
        let root = a.add(None, "root", Isometry3::identity(), MassProperties::zero());
        let left = a.add(Some(root), "left", Isometry3::identity(), cube());
        let right = a.add(
            Some(root),
            "right",
            Isometry3::translation(1.0, 0.0, 0.0),
            cube(),
        );
        let t = a.total(root).unwrap();
        assert!((t.com - Vector3::new(0.5, 0.0, 0.0)).norm() < 1e-15);
        let expected = Matrix3::from_diagonal(&Vector3::new(1.0 / 3.0, 5.0 / 6.0, 5.0 / 6.0));
        assert!((t.inertia - expected).norm() < 1e-14);
        // double the right cube's density: the left one is untouched
        let mut heavy = cube();
        heavy.mass *= 2.0;
        heavy.inertia *= 2.0;
        a.set_own(right, heavy);
        assert_eq!(a.total(left).unwrap(), cube());
        assert!((a.total(root).unwrap().mass - 3.0).abs() < 1e-15);
        assert!((a.total(root).unwrap().com.x - 2.0 / 3.0).abs() < 1e-15);
        // moving a part rotates and shifts its contribution
        a.set_placement(
            right,
            Isometry3::from_parts(
                Translation3::new(0.0, 1.0, 0.0),
                UnitQuaternion::from_euler_angles(0.0, 0.0, 0.7),
            ),
        );
        assert!((a.total(root).unwrap().com.y - 2.0 / 3.0).abs() < 1e-15);
    }
}
