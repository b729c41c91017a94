# The planner API inside the cluster. Planning is stateless CPU work: any
# replica answers any POST /v1/plans, and the answer is the whole plan.
apiVersion: v1
kind: Service
metadata:
  name: vsplan
  labels: {app.kubernetes.io/name: vsplan}
spec:
  selector: {app.kubernetes.io/name: vsplan, app.kubernetes.io/component: planner}
  ports:
    - name: http
      port: 80
      targetPort: http
      protocol: TCP
