# Voluntary disruptions (node drains, upgrades) keep one planner serving.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: vsplan
  labels: {app.kubernetes.io/name: vsplan}
spec:
  minAvailable: 1
  selector:
    matchLabels: {app.kubernetes.io/name: vsplan, app.kubernetes.io/component: planner}
